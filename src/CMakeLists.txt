include(GNUInstallDirs)

# Three library targets (docs/style.md, "Encoder / decoder / shared"): the decoder never links
# encoder code, so the WASM decoder stays small.

# --- salient::decoder: core, entropy engine, stream format, shared complex/kd-tree, decoder.
add_library(salient_decoder
  core/status.cpp
  mesh/mesh.cpp
  entropy/bit_model.cpp
  entropy/range_decoder.cpp
  bitstream/header.cpp
  core/params.cpp
  complex/complex.cpp
  codec/split_models.cpp
  codec/decoder.cpp
  codec/isolated_tree.cpp
  codec/drawn_means.cpp
  codec/level_flips.cpp
  codec/lod_mesh.cpp
  codec/node_layout.cpp
  codec/placement.cpp
  properties/property_types.cpp
  properties/color.cpp
  properties/normal.cpp
  properties/scalar.cpp
)
# In the WebAssembly package (issue 11: at most 80 KB gzipped) the parts a decode runs once,
# or once per level drawn, are compiled for size: the header, statuses, parameters, the
# models' first state, the mesh model and the properties' dequantization. The event loop and
# placement (whose thin-plate pass is most of the time a viewer spends on a level) keep -O3.
if(SALIENT_WASM)
  set_source_files_properties(core/status.cpp mesh/mesh.cpp bitstream/header.cpp core/params.cpp codec/isolated_tree.cpp
    codec/split_models.cpp properties/property_types.cpp properties/color.cpp properties/normal.cpp properties/scalar.cpp
    PROPERTIES COMPILE_OPTIONS -Oz)
endif()
target_include_directories(salient_decoder
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The decoder's cache hints (Complex::prefetch_*) are loops that do nothing but prefetch. Under
# the C++ forward-progress rule (-ffinite-loops, on by default) GCC 12 deletes such loops
# whenever it sees their whole body, and silently lost a tenth of the decoder's speed.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-finite-loops SALIENT_HAVE_NO_FINITE_LOOPS)
if(SALIENT_HAVE_NO_FINITE_LOOPS)
  target_compile_options(salient_decoder PRIVATE -fno-finite-loops)
endif()
add_library(salient::decoder ALIAS salient_decoder)
# The WebAssembly build (web/) needs only the decoder.
if(SALIENT_WASM)
  return()
endif()
# Natively, placement's passes over a large level run on the cores (codec/placement.cpp); the
# WebAssembly decoder has no threads and runs them in order, with the same result.
target_link_libraries(salient_decoder PRIVATE TBB::tbb)
target_compile_definitions(salient_decoder PRIVATE SALIENT_PARALLEL_PLACEMENT=1)

# --- salient::encoder: everything the encoder adds.
add_library(salient_encoder
  core/encoder_options.cpp
  entropy/range_encoder.cpp
  codec/encoder.cpp
  codec/cut_choice.cpp
  codec/placement_choice.cpp
  kdtree/saliency.cpp
  properties/curvature.cpp
  properties/curvature_surface.cpp
)
target_include_directories(salient_encoder
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(salient_encoder PUBLIC salient_decoder PRIVATE Eigen3::Eigen TBB::tbb)
if(SALIENT_HAVE_NO_FINITE_LOOPS)
  target_compile_options(salient_encoder PRIVATE -fno-finite-loops)  # its walk takes the same cache hints
endif()
add_library(salient::encoder ALIAS salient_encoder)

# --- salient::salient: the codec plus file formats and samples.
add_library(salient_salient
  io/file_io.cpp
  io/read_mesh.cpp
  io/ply_reader.cpp
  io/ply_writer.cpp
  io/write_mesh.cpp
  io/obj_writer.cpp
  io/gltf_writer.cpp
  io/vtk_writer.cpp
  io/vtp_writer.cpp
  io/off_reader.cpp
  io/obj_reader.cpp
  io/vtk_reader.cpp
  io/vtp_reader.cpp
  mesh/samples.cpp
)
target_include_directories(salient_salient
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The VTK XML reader parses XML with tinyxml2 and inflates zlib-compressed arrays with zlib (both
# Debian-packaged: libtinyxml2-dev, zlib1g-dev). Their imported targets are made global because a
# static library's private dependencies are linked again by every target that links it.
find_package(tinyxml2 REQUIRED)
find_package(ZLIB REQUIRED)
# The glTF writer serialises through tinygltf (Debian libtinygltf-dev, a shared library).
find_package(TinyGLTF REQUIRED)
set_target_properties(tinyxml2::tinyxml2 ZLIB::ZLIB TinyGLTF::TinyGLTF PROPERTIES IMPORTED_GLOBAL TRUE)
target_link_libraries(salient_salient PUBLIC salient_encoder
  PRIVATE tinyobjloader::tinyobjloader_double tinyxml2::tinyxml2 ZLIB::ZLIB TinyGLTF::TinyGLTF)
add_library(salient::salient ALIAS salient_salient)

# --- salient_metrics: surface distance, colour error and rendered views (include/salient/metrics.h),
# part of salient::salient. Embree, TBB and stb stay private to it.
add_library(salient_metrics
  metrics/surface_sampling.cpp
  metrics/distance.cpp
  metrics/color_error.cpp
  metrics/render.cpp
  metrics/png.cpp
  metrics/eval.cpp
)
target_include_directories(salient_metrics
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${STB_INCLUDE_DIR})
target_link_libraries(salient_metrics PUBLIC salient_decoder PRIVATE embree TBB::tbb fmt::fmt)
target_link_libraries(salient_salient PUBLIC salient_metrics)

# --- rate–distortion sweeps, plots and pictures (include/salient/rd.h), part of salient::salient.
# They render through src/metrics (whose headers include Embree's) and write JSON with nlohmann-json.
set(SALIENT_RD_SOURCES
  rd/canvas.cpp
  rd/plot.cpp
  rd/reference.cpp
  rd/report.cpp
  rd/sweep.cpp
)
target_sources(salient_salient PRIVATE ${SALIENT_RD_SOURCES})
target_include_directories(salient_salient PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(salient_salient PRIVATE embree fmt::fmt nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)

# --- cmake --install: the public headers, the libraries and a CMake package, so that another
# project says find_package(salient CONFIG REQUIRED) and links salient::decoder (tests/consumer).
set_target_properties(salient_decoder PROPERTIES EXPORT_NAME decoder)
set_target_properties(salient_encoder PROPERTIES EXPORT_NAME encoder)
set_target_properties(salient_salient PROPERTIES EXPORT_NAME salient)
set_target_properties(salient_metrics PROPERTIES EXPORT_NAME metrics)
install(TARGETS salient_decoder salient_encoder salient_salient salient_metrics EXPORT salientTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/salient DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SALIENT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/salient)
install(EXPORT salientTargets NAMESPACE salient:: DESTINATION ${SALIENT_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/salientConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/salientConfig.cmake INSTALL_DESTINATION ${SALIENT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/salientConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/salientConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/salientConfigVersion.cmake
        DESTINATION ${SALIENT_CMAKE_DIR})
