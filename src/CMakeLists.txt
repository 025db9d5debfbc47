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
  codec/lod_mesh.cpp
  codec/placement.cpp
  properties/property_types.cpp
  properties/color.cpp
  properties/normal.cpp
  properties/scalar.cpp
)
target_include_directories(salient_decoder
  PUBLIC ${PROJECT_SOURCE_DIR}/include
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

# --- salient::encoder: everything the encoder adds.
add_library(salient_encoder
  entropy/range_encoder.cpp
  codec/encoder.cpp
  kdtree/saliency.cpp
  properties/curvature.cpp
  properties/curvature_surface.cpp
)
target_include_directories(salient_encoder
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(salient_encoder PUBLIC salient_decoder PRIVATE Eigen3::Eigen TBB::tbb)
add_library(salient::encoder ALIAS salient_encoder)

# --- salient::salient: the codec plus file formats and samples.
add_library(salient_salient
  io/file_io.cpp
  io/read_mesh.cpp
  io/ply_reader.cpp
  io/ply_writer.cpp
  io/off_reader.cpp
  io/obj_reader.cpp
  io/vtk_reader.cpp
  io/vtp_reader.cpp
  mesh/samples.cpp
)
target_include_directories(salient_salient
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The VTK XML reader parses XML with tinyxml2 and inflates zlib-compressed arrays with zlib (both
# Debian-packaged: libtinyxml2-dev, zlib1g-dev). Their imported targets are made global because a
# static library's private dependencies are linked again by every target that links it.
find_package(tinyxml2 REQUIRED)
find_package(ZLIB REQUIRED)
set_target_properties(tinyxml2::tinyxml2 ZLIB::ZLIB PROPERTIES IMPORTED_GLOBAL TRUE)
target_link_libraries(salient_salient PUBLIC salient_encoder
  PRIVATE tinyobjloader::tinyobjloader_double tinyxml2::tinyxml2 ZLIB::ZLIB)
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
  PUBLIC ${PROJECT_SOURCE_DIR}/include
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
