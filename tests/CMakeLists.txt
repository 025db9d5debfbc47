include(GoogleTest)

# Where the shared public meshes live; tests skip cleanly when the folder is absent.
set(SALIENT_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/data/meshes" CACHE PATH "Shared test meshes")

function(salient_test name)
  foreach(src ${ARGN})
    # A missing source is an error: a warning let a test disappear from the suite unnoticed.
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      message(FATAL_ERROR "test source tests/${src} of ${name} is missing")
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
salient_test(core_test core_test.cpp)
add_test(NAME cli_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:salient>)
salient_test(io_test io_test.cpp io_ply_test.cpp io_fuzz_test.cpp)
salient_test(samples_test samples_test.cpp)
salient_test(codec_test codec_test.cpp)
salient_test(geometry_contexts_test geometry_contexts_test.cpp)
salient_test(connectivity_context_test connectivity_context_test.cpp)
salient_test(decoder_hostile_test decoder_hostile_test.cpp)
salient_test(metrics_test metrics_test.cpp)
salient_test(io_vtk_test io_vtk_test.cpp)
salient_test(input_validation_test input_validation_test.cpp)
if(TARGET io_vtk_test)
  target_link_libraries(io_vtk_test PRIVATE ZLIB::ZLIB)  # the test compresses arrays with zlib's compress()
endif()
salient_test(properties_test properties_test.cpp)
salient_test(rd_test rd_test.cpp)
salient_test(data_split_test data_split_test.cpp)
salient_test(curvature_test curvature_test.cpp curvature_drive_test.cpp)
salient_test(golden_stream_test golden_stream_test.cpp)
target_compile_definitions(golden_stream_test PRIVATE SALIENT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(curvature_test PRIVATE TBB::tbb)  # the test limits the thread count
salient_test(lod_test lod_test.cpp)
salient_test(centroid_test centroid_test.cpp)
salient_test(outline_points_test outline_points_test.cpp)
salient_test(drawn_means_test drawn_means_test.cpp)
salient_test(level_flips_test level_flips_test.cpp)
salient_test(cut_choice_test cut_choice_test.cpp)
salient_test(isolated_tree_test isolated_tree_test.cpp)
# Every output format read back by independent readers (meshio, VTK, the glTF-Validator via npm ci).
add_test(NAME interop_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop/run.sh $<TARGET_FILE:salient>
         ${CMAKE_CURRENT_BINARY_DIR}/interop ${SALIENT_SHARED_MESHES})
set_tests_properties(interop_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
add_test(NAME cli_interop_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_interop_test.sh $<TARGET_FILE:salient>)
# cmake --install, then an outside project built against the installed package (tests/consumer).
add_test(NAME consumer_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
         $<TARGET_FILE:salient> ${CMAKE_CURRENT_BINARY_DIR}/consumer)
# The Python module (bindings/python), built by the test in a position-independent build of its own.
add_test(NAME python_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/run.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:salient> ${CMAKE_CURRENT_BINARY_DIR}/python ${SALIENT_SHARED_MESHES})
set_tests_properties(python_test PROPERTIES TIMEOUT 1200)
