include(GoogleTest)

# Where the shared public meshes live; tests skip cleanly when the folder is absent.
set(SALIENT_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/data/meshes" CACHE PATH "Shared test meshes")

function(salient_test name)
  foreach(src ${ARGN})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(WARNING "test source ${src} missing: ${name} not built")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE salient::salient GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SALIENT_SHARED_MESHES="${SALIENT_SHARED_MESHES}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Each test file is listed by its owner; keep one line per executable.
salient_test(entropy_test entropy_test.cpp)
add_test(NAME cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:salient>)
salient_test(io_test io_test.cpp io_ply_test.cpp io_fuzz_test.cpp)
salient_test(samples_test samples_test.cpp)
salient_test(codec_test codec_test.cpp)
salient_test(decoder_hostile_test decoder_hostile_test.cpp)
