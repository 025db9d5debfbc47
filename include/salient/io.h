// Mesh file readers and writers. Every reader treats its input as hostile: checked reads,
// counts checked against the file size before allocating, a Status naming the problem.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "salient/mesh.h"
#include "salient/status.h"

namespace salient {

/// What a reader noticed and changed; the CLI prints each note on stderr.
struct ReadReport {
  std::vector<std::string> notes;  // e.g. "triangulated 129 quads into 258 triangles"
};

/// Common to every reader: polygons are fan-triangulated (v0, vi, vi+1) and faces with fewer than
/// three corners dropped, each noted in `report`; unreferenced vertices and point clouds are kept;
/// faces keep their orientation and repeated indices as read; values of kFloat32 attributes are
/// rounded to float. Text lines may end in LF, CRLF or CR. What a reader returns has passed
/// check_mesh (mesh.h): a defect in a file is kCorruptData (a non-finite value, a value outside
/// its type, an index out of range naming its face), or kLimitExceeded for sizes above
/// MeshLimits (a header's vertex count is checked before anything is allocated) and spans no
/// double holds. kTruncated when the input ends early (or its header's counts need more bytes
/// than follow).
///
/// Reads PLY, OFF/COFF, OBJ, legacy VTK or VTK XML PolyData (.vtp), chosen by extension
/// (case-insensitive), then by content: an unknown extension, or a signature contradicting it
/// ('ply', an OFF keyword, '# vtk DataFile', '<VTKFile'). Messages start with the path.
Expected<Mesh> read_mesh(const std::string& path, ReadReport* report = nullptr);

/// ASCII and binary (both byte orders). Non-x/y/z vertex properties become attributes of their
/// own name and type; faces come from a `vertex_indices` (or `vertex_index`) list; other face
/// properties and other elements are skipped with a note.
Expected<Mesh> read_ply(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);
/// OFF, COFF, NOFF, CNOFF. Colours become red, green, blue (and alpha): kUInt8 when written as
/// integers above 1, else kFloat32 as written (0..1). Normals become nx, ny, nz. Per-face values
/// after a face's indices are ignored with a note.
Expected<Mesh> read_off(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);
/// Via tinyobjloader. `v x y z r g b` colours (on every vertex) become kFloat32 red, green, blue.
/// Only v/vt/vn/f statements are read; every number in them must be finite. Normals (vn) become
/// kFloat64 nx, ny, nz and texture coordinates (vt) texture_u, texture_v, each only when every
/// face corner names one (else dropped with a note); a position whose corners carry different
/// ones is split into one vertex per distinct pair, the copies after the file's vertices (noted).
/// Otherwise vertex order is the file's. Coordinates keep double precision (the double build of
/// tinyobjloader is linked).
Expected<Mesh> read_obj(const std::string& path, ReadReport* report = nullptr);
/// OBJ from bytes already in memory (read_obj and read_mesh use it after read_file).
Expected<Mesh> read_obj_bytes(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);

/// VTK surfaces with their point data, as ParaView writes them (read_vtk: legacy .vtk, ASCII or
/// binary, POLYDATA or UNSTRUCTURED_GRID, classic or version-5 cell layout; read_vtp: XML
/// PolyData, arrays inline ascii/base64 or appended raw/base64, optionally zlib-compressed, one
/// Piece). Points become positions. Triangles, quads, pixels and polygons (VTK cell types 5, 9,
/// 8, 7; PolyData polys) are fan-triangulated; triangle strips (type 6, strips) become triangles of
/// alternating order so all keep the first one's orientation; each conversion is noted. Other cells
/// (vertices, lines, volume cells, higher-order cells) are skipped with a note naming their counts;
/// an unstructured grid whose cells are all volume or higher-order cells is an error, as it has no
/// surface to read. Each point array becomes attributes named after it: one component -> NAME;
/// three (vectors, normals) -> NAME_x, NAME_y, NAME_z; otherwise NAME_0, NAME_1, ... Types follow
/// the array's (float -> kFloat32, double -> kFloat64, int -> kInt32, unsigned_char -> kUInt8, ...;
/// 64-bit integers -> kInt32/kUInt32 when every value fits, else kFloat64 with a note). A name
/// already taken gets a _2 suffix, with a note. Cell data, field data, lookup tables and string
/// arrays are ignored with a note.
Expected<Mesh> read_vtk(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);
Expected<Mesh> read_vtp(const std::vector<uint8_t>& bytes, ReadReport* report = nullptr);

enum class PlyEncoding : uint8_t { kBinaryLittleEndian, kAscii };

/// PLY bytes for a mesh: x y z as float (double if `double_positions`, or if some coordinate is
/// non-zero and outside float's normal range, where float would turn it into infinity or lose
/// it towards zero), then every attribute
/// with its own name and type, then faces as "uchar uint vertex_indices". Integer attribute
/// values are rounded and clamped to their type (NaN as 0); ASCII numbers are the shortest text
/// that reads back to the same float or double, so both encodings round-trip exactly.
std::vector<uint8_t> write_ply(const Mesh& mesh, PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian,
                               bool double_positions = false);

/// The same bytes as write_ply, streamed into `path` atomically (as write_file_atomic) in
/// blocks: the whole file is never held in memory.
Status write_ply_file(const std::string& path, const MeshSource& mesh,
                      PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian, bool double_positions = false);

/// The same bytes as write_ply, from a MeshSource, in memory (for standard output).
std::vector<uint8_t> write_ply(const MeshSource& mesh, PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian,
                               bool double_positions = false);

/// Output formats of `decode` and `convert`, chosen by the output's extension (or --format).
enum class MeshFormat : uint8_t { kPly, kObj, kGltf, kGlb, kVtp, kVtk };
const char* mesh_format_name(MeshFormat format);  // "ply", "obj", "gltf", "glb", "vtp", "vtk"
Expected<MeshFormat> parse_mesh_format(const std::string& name);
/// By the extension of `path`, case-insensitive; kInvalidArgument naming it for any other.
Expected<MeshFormat> mesh_format_for_path(const std::string& path);

struct WriteOptions {
  MeshFormat format = MeshFormat::kPly;
  bool ascii = false;             // PLY, VTK, VTP: text rather than binary (OBJ is text, glTF JSON)
  bool double_positions = false;  // PLY, OBJ, VTK, VTP: x y z as double (glTF holds floats only)
  bool colors_as_uchar = false;   // colour channels as 8-bit integers 0..255, whatever their type
};

/// What a writer could not keep; the CLI prints each note on stderr.
struct WriteReport {
  std::vector<std::string> notes;  // e.g. "OBJ has no slot for 'quality': not written"
};

/// Writes `mesh` in `options.format`, keeping every attribute the format can hold:
/// - PLY: as write_ply_file.
/// - OBJ: `v x y z r g b` (colours on 0..1, as tinyobjloader and Blender read them), `vn` normals
///   shared by index (`f a//a ...`); alpha and other attributes are left out with a note.
/// - glTF 2.0 (.gltf: JSON with the buffer embedded as base64; .glb: binary): POSITION (float),
///   NORMAL (unit normals; others as custom attributes), COLOR_0 (unsigned byte or short
///   normalized when read so, else float), every other attribute as `_NAME` in its own type where
///   glTF has it (8/16-bit integers, float), else float with a note when a value changes; faces as
///   32-bit indices, a point cloud as POINTS.
/// - VTK legacy (.vtk): an UNSTRUCTURED_GRID of triangles (vertex cells for a point cloud), every
///   attribute a point-data FIELD array of its own name and type; binary big-endian or ASCII.
/// - VTK XML PolyData (.vtp): Polys (Verts for a point cloud), every attribute a PointData
///   DataArray of its own name and type; raw appended data or ASCII.
/// Integer values are rounded and clamped to their type; text numbers read back exactly.
/// Streamed into `path` atomically (as write_file_atomic): no partial file on any error.
Status write_mesh_file(const std::string& path, const MeshSource& mesh, const WriteOptions& options,
                       WriteReport* report = nullptr);
/// The same bytes in memory (for standard output).
Expected<std::vector<uint8_t>> write_mesh_bytes(const MeshSource& mesh, const WriteOptions& options,
                                                WriteReport* report = nullptr);

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, then rename, so a
/// failure never leaves a partial output file behind.
Status write_file_atomic(const std::string& path, const std::vector<uint8_t>& bytes);
Expected<std::vector<uint8_t>> read_file(const std::string& path, uint64_t max_bytes = (1ull << 32));

}  // namespace salient
