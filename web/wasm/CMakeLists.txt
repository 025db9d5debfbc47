# The WebAssembly decoder (issue 11): salient::decoder and its C ABI, linked by emscripten into
# salient_wasm.wasm and its JavaScript glue, which web/scripts/build.mjs wraps into an ES module.
# Configured by `emcmake cmake -DSALIENT_WASM=ON` (web/scripts/build.mjs).
add_executable(salient_wasm salient_wasm.cpp)
target_link_libraries(salient_wasm PRIVATE salient::decoder)
target_include_directories(salient_wasm PRIVATE ${PROJECT_SOURCE_DIR}/src)

# The exports, listed once here (their JavaScript side is web/src/decoder.js).
set(SALIENT_WASM_EXPORTS malloc free
  salient_create salient_destroy salient_staging salient_feed salient_paused salient_read_header
  salient_error_message salient_error_offset
  salient_has_header salient_complete salient_events salient_bytes_consumed
  salient_vertex_count salient_triangle_count salient_header_bytes salient_split_mode
  salient_build_level salient_release_level salient_level_vertices salient_level_triangles
  salient_level_positions salient_level_indices salient_level_attribute_count
  salient_level_attribute_name salient_level_attribute_type salient_level_attribute_data)
list(TRANSFORM SALIENT_WASM_EXPORTS PREPEND "_")
list(JOIN SALIENT_WASM_EXPORTS "," SALIENT_WASM_EXPORT_LIST)

set_target_properties(salient_wasm PROPERTIES OUTPUT_NAME salient_wasm SUFFIX .js)
target_link_options(salient_wasm PRIVATE
  -sMODULARIZE=1 -sEXPORT_NAME=createSalientModule
  # The WASM is a file of its own, not base64 in the glue (-sSINGLE_FILE): base64 cost 17.5 KB
  # of the gzipped package, and a file can be compiled once and shared by every instance.
  # web/src/decoder.js finds it beside the glue and hands it to the glue's instantiateWasm
  # hook, so the glue's own fetch of it (and its locateFile path) is never used.
  -sENVIRONMENT=web,worker   # plain browser code; Node 20 runs it too (given the instance)
  -sFILESYSTEM=0 -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
  # The package's size (issue 11: at most 80 KB gzipped). The sources are compiled at -O3
  # (Release); -Oz here only sets how binaryen rewrites the linked module and how the glue is
  # minified: 9% smaller gzipped, and the same decode time in Node 20 (best of five, 1M-vertex
  # sphere). emmalloc instead of dlmalloc: 2.7 KB less, same time (the decoder allocates its
  # big arrays once, and few small blocks).
  -Oz -sMALLOC=emmalloc
  -sDISABLE_EXCEPTION_CATCHING=1
  "-sEXPORTED_FUNCTIONS=${SALIENT_WASM_EXPORT_LIST}"
  "-sEXPORTED_RUNTIME_METHODS=[]"
  "SHELL:--extern-post-js ${CMAKE_CURRENT_SOURCE_DIR}/export_default.js")
