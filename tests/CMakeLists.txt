include(GoogleTest)

# Where the shared public meshes live; tests skip cleanly when the folder is absent.
set(SALIENT_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/data/meshes" CACHE PATH "Shared test meshes")

function(salient_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE salient::salient GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SALIENT_SHARED_MESHES="${SALIENT_SHARED_MESHES}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Each test file is listed by its owner; keep one line per executable.
