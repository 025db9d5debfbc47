# Three library targets (docs/style.md, "Encoder / decoder / shared"): the decoder never links
# encoder code, so the WASM decoder stays small.

# --- salient::decoder: core, entropy engine, stream format, shared kd-tree/complex, decoder.
add_library(salient_decoder
  core/status.cpp
  mesh/mesh.cpp
  entropy/bit_model.cpp
  entropy/range_decoder.cpp
  bitstream/header.cpp
  codec/params.cpp
  codec/complex.cpp
  codec/split_models.cpp
  codec/decoder.cpp
)
target_include_directories(salient_decoder
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_library(salient::decoder ALIAS salient_decoder)

# --- salient::encoder: everything the encoder adds.
add_library(salient_encoder
  entropy/range_encoder.cpp
  codec/encoder.cpp
)
target_include_directories(salient_encoder
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(salient_encoder PUBLIC salient_decoder)
add_library(salient::encoder ALIAS salient_encoder)

# --- salient::salient: the codec plus file formats and samples.
add_library(salient_salient
  io/file_io.cpp
  io/read_mesh.cpp
  io/ply_reader.cpp
  io/ply_writer.cpp
  io/off_reader.cpp
  io/obj_reader.cpp
  mesh/samples.cpp
)
target_include_directories(salient_salient
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(salient_salient PUBLIC salient_encoder PRIVATE tinyobjloader::tinyobjloader_double)
add_library(salient::salient ALIAS salient_salient)
