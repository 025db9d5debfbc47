add_executable(salient
  main.cpp
  commands.cpp
  output_format.cpp
  attribute_select.cpp
  progress.cpp
  info.cpp
  draco.cpp
)
target_include_directories(salient PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(salient PRIVATE salient::salient CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(salient PRIVATE SALIENT_VERSION="${PROJECT_VERSION}")
install(TARGETS salient RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
