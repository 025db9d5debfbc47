#include "commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "json_writer.h"
#include "salient/decoder.h"
#include "salient/encoder.h"
#include "metrics/json_number.h"
#include "salient/io.h"
#include "salient/metrics.h"
#include "salient/mesh.h"
#include "salient/params.h"
#include "salient/rd.h"
#include "salient/samples.h"
#include "salient/stream_info.h"

namespace salient::cli {
namespace {

// Inputs at least this large get a progress indication while encoding (unless --quiet).
constexpr size_t kProgressVertices = 100000;

// Bits per vertex, always over the vertices of the full mesh (README, "Bits per vertex").
double bpv(double bits, uint64_t vertices) { return vertices ? bits / static_cast<double>(vertices) : 0.0; }

double part_bits(const CostReport& cost, CostPart part) { return cost.bits[static_cast<size_t>(part)]; }

void note(const std::string& text) { fmt::print(stderr, "note: {}\n", text); }

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s;
}

std::vector<std::string> attribute_names(const Mesh& mesh) {
  std::vector<std::string> names;
  names.reserve(mesh.attributes.size());
  for (const VertexAttribute& a : mesh.attributes) names.push_back(a.name);
  return names;
}

// Reads a mesh file and prints what the reader noticed (unless quiet).
Expected<Mesh> read_input_mesh(const std::string& path, bool quiet) {
  ReadReport report;
  Expected<Mesh> mesh = read_mesh(path, &report);
  if (!mesh) return mesh;
  if (!quiet) {
    for (const std::string& n : report.notes) note(fmt::format("{}: {}", path, n));
  }
  return mesh;
}

Expected<std::vector<uint8_t>> read_stream(const std::string& path) { return read_file(path); }

PlyEncoding ply_encoding(bool ascii) { return ascii ? PlyEncoding::kAscii : PlyEncoding::kBinaryLittleEndian; }

}  // namespace

namespace {

/// --color, --color-bits, --qn and --qs into the stream's property parameters.
Status parse_property_params(const EncodeArgs& args, PropertyParams& p) {
  Expected<ColorSpace> space = parse_color_space(args.color);
  if (!space) return space.status();
  p.color = *space;
  int l = 0, u = 0, v = 0;
  char extra = 0;
  if (std::sscanf(args.color_bits.c_str(), "%d,%d,%d%c", &l, &u, &v, &extra) != 3)
    return {StatusCode::kInvalidArgument, "--color-bits takes three numbers L,u,v, got '" + args.color_bits + "'"};
  p.color_bits = {l, u, v};
  p.normal_bits = args.normal_bits;
  p.normals_as_directions = args.normals_as_directions;
  for (const std::string& s : args.scalar_bits) {
    const size_t eq = s.rfind('=');
    const std::string bits = eq == std::string::npos ? s : s.substr(eq + 1);
    int b = 0;
    if (std::sscanf(bits.c_str(), "%d%c", &b, &extra) != 1)
      return {StatusCode::kInvalidArgument, "--qs takes B or NAME=B, got '" + s + "'"};
    if (eq == std::string::npos) {
      p.scalar_bits = b;
    } else {
      p.scalar_bits_by_name[s.substr(0, eq)] = b;
    }
  }
  return Status::ok();
}

/// --order: "auto" is the data-driven order with data-driven cuts, largest first otherwise.
Expected<std::optional<RefinementOrder>> parse_order(const std::string& name) {
  if (name == "auto") return std::optional<RefinementOrder>();
  Expected<RefinementOrder> order = parse_refinement_order(name);
  if (!order) return order.status();
  return std::optional<RefinementOrder>(*order);
}

}  // namespace

Status run_encode(const EncodeArgs& args) {
  StreamParams params;
  params.position_bits = args.position_bits;
  Expected<SplitMode> split = parse_split_mode(args.split);
  if (!split) return split.status();
  params.split = *split;
  Expected<std::optional<RefinementOrder>> order = parse_order(args.order);
  if (!order) return order.status();
  params.order = order->value_or(default_order(params.split));
  params.nmax = args.nmax;
  params.data_share = args.data_share;
  SALIENT_RETURN_IF_ERROR(parse_property_params(args, params.properties));
  SALIENT_RETURN_IF_ERROR(params.validate());

  Expected<Mesh> mesh = read_input_mesh(args.input, args.quiet);
  if (!mesh) return mesh.status();

  if (!args.quiet) {
    if (args.draco_level) note(fmt::format("-cl {} has no effect: salient has one compression level", *args.draco_level));
  }

  EncoderOptions options;
  options.progress = !args.quiet && mesh->vertex_count() >= kProgressVertices;
  Expected<std::vector<DriveTerm>> drive = parse_drive(args.drive);
  if (!drive) return drive.status();
  options.drive = std::move(*drive);
  options.saliency_threshold = args.threshold;
  SALIENT_RETURN_IF_ERROR(options.validate());

  Expected<EncodeResult> result = encode(*mesh, params, options);
  if (!result) return result.status();
  SALIENT_RETURN_IF_ERROR(write_file_atomic(args.output, result->bytes));

  const uint64_t vertices = mesh->vertex_count();
  const uint64_t faces = mesh->triangles.size();
  const uint64_t bytes = result->bytes.size();
  const CostReport& cost = result->cost;
  if (!args.quiet && result->dropped_triangles > 0) {
    note(fmt::format("dropped {} faces with a repeated vertex or duplicating another face", result->dropped_triangles));
  }
  if (args.json) {
    JsonObject j;
    j.add("input", args.input);
    j.add("output", args.output);
    j.add("position_bits", args.position_bits);
    j.add("split", split_mode_name(params.split));
    j.add("vertices", vertices);
    j.add("faces", faces);
    j.add("bytes", bytes);
    j.add("bpv", bpv(8.0 * static_cast<double>(bytes), vertices));
    j.add("geometry_bits", part_bits(cost, CostPart::kGeometry));
    j.add("connectivity_bits", part_bits(cost, CostPart::kConnectivity));
    j.add("orientation_bits", part_bits(cost, CostPart::kOrientation));
    j.add("geometry_bpv", bpv(part_bits(cost, CostPart::kGeometry), vertices));
    j.add("connectivity_bpv", bpv(part_bits(cost, CostPart::kConnectivity), vertices));
    j.add("orientation_bpv", bpv(part_bits(cost, CostPart::kOrientation), vertices));
    j.add("events", result->event_count);
    j.add("dropped_triangles", result->dropped_triangles);
    const StreamHeader header = *read_header(result->bytes);
    for (size_t p = 0; p < header.properties.size(); ++p)
      j.add(header.properties[p].label() + "_bpv", bpv(cost.property_bits[p], vertices));
    fmt::print("{}", j.str());
  } else if (!args.quiet) {
    fmt::print("encoded {} vertices, {} faces into {} bytes: {:.3f} bpv (geometry {:.3f}, connectivity {:.3f}, "
               "orientation {:.3f}) -> {}\n",
               vertices, faces, bytes, bpv(8.0 * static_cast<double>(bytes), vertices),
               bpv(part_bits(cost, CostPart::kGeometry), vertices),
               bpv(part_bits(cost, CostPart::kConnectivity), vertices),
               bpv(part_bits(cost, CostPart::kOrientation), vertices), args.output);
    const StreamHeader header = *read_header(result->bytes);
    for (size_t p = 0; p < header.properties.size(); ++p) {
      const PropertyDescriptor& d = header.properties[p];
      fmt::print("  {}: {:.3f} bpv\n", d.label(), bpv(cost.property_bits[p], vertices));
      if (d.kind == PropertyKind::kScalar && d.sources[0].name == "nx")
        note("nx ny nz are not unit vectors: kept as three scalars (--normals-as-directions codes their directions)");
    }
  }
  return Status::ok();
}

Status run_decode(const DecodeArgs& args) {
  Expected<std::vector<uint8_t>> bytes = read_stream(args.input);
  if (!bytes) return bytes.status();
  const std::span<const uint8_t> all(*bytes);

  DecodeOptions options;
  options.track_cost = false;  // `decode` reports no costs; `info` does
  options.build_mesh = false;  // the PLY is written straight from the decoder's state
  Expected<StreamHeader> header = read_header(all, options.limits);
  if (!header) return header.status();

  if (args.bytes) {
    options.max_bytes = *args.bytes;
  } else if (args.bpv) {
    const double b = std::floor(*args.bpv * static_cast<double>(header->vertex_count) / 8.0);
    options.max_bytes = b >= static_cast<double>(UINT64_MAX) ? UINT64_MAX : static_cast<uint64_t>(b);
  }
  if (options.max_bytes < header->header_bytes) {
    return Status(StatusCode::kInvalidArgument,
                  fmt::format("a prefix of {} bytes does not hold the {}-byte header; ask for more", options.max_bytes,
                              header->header_bytes));
  }

  Expected<DecodeResult> result = decode(all, options);
  if (!result) return result.status();
  const MeshSource& mesh = *result->source;
  SALIENT_RETURN_IF_ERROR(write_ply_file(args.output, mesh, ply_encoding(args.ascii)));

  const uint64_t full_vertices = header->vertex_count;
  if (args.json) {
    JsonObject j;
    j.add("input", args.input);
    j.add("output", args.output);
    j.add("vertices", static_cast<uint64_t>(mesh.vertex_count()));
    j.add("faces", static_cast<uint64_t>(mesh.triangle_count()));
    j.add("full_vertices", full_vertices);
    j.add("full_triangles", header->triangle_count);
    j.add("bytes_used", result->bytes_used);
    j.add("stream_bytes", static_cast<uint64_t>(bytes->size()));
    j.add("bpv", bpv(8.0 * static_cast<double>(result->bytes_used), full_vertices));
    j.add("events", result->events);
    j.add("complete", result->complete);
    fmt::print("{}", j.str());
  } else if (!args.quiet) {
    fmt::print("decoded {} of {} vertices, {} faces from {} of {} bytes ({:.3f} bpv), {} events, {} -> {}\n",
               mesh.vertex_count(), full_vertices, mesh.triangle_count(), result->bytes_used,
               bytes->size(), bpv(8.0 * static_cast<double>(result->bytes_used), full_vertices), result->events,
               result->complete ? "complete" : "partial", args.output);
  }
  return Status::ok();
}

Status run_info(const InfoArgs& args) {
  Expected<std::vector<uint8_t>> bytes = read_stream(args.input);
  if (!bytes) return bytes.status();
  const std::span<const uint8_t> all(*bytes);
  Expected<StreamHeader> header = read_header(all);
  if (!header) return header.status();
  const StreamHeader& h = *header;

  // Text output shows the header even when the payload turns out to be corrupt; JSON output is
  // all or nothing.
  if (!args.json) {
    fmt::print("{:<16}{}\n", "format_version", h.format_version);
    fmt::print("{:<16}{}\n", "position_bits", h.params.position_bits);
    fmt::print("{:<16}{}\n", "split", split_mode_name(h.params.split));
    if (h.params.split == SplitMode::kData) {
      fmt::print("{:<16}{}\n", "nmax", h.params.nmax);
      fmt::print("{:<16}{}\n", "data_share", h.params.data_share);
    }
    fmt::print("{:<16}{}\n", "order", refinement_order_name(h.params.order));
    if (h.params.order == RefinementOrder::kData) {
      fmt::print("{:<16}{}\n", "order_gain", h.params.order_gain);
      fmt::print("{:<16}{}\n", "order_step", h.params.order_step);
    }
    fmt::print("{:<16}{}\n", "vertex_count", h.vertex_count);
    fmt::print("{:<16}{}\n", "triangle_count", h.triangle_count);
    fmt::print("{:<16}{} {} {}\n", "origin", h.origin[0], h.origin[1], h.origin[2]);
    fmt::print("{:<16}{}\n", "cube_size", h.cube_size);
    fmt::print("{:<16}{}\n", "header_bytes", h.header_bytes);
    for (const PropertyDescriptor& d : h.properties) {
      std::string bits;
      for (uint8_t b : d.bits) bits += (bits.empty() ? "" : ",") + std::to_string(b);
      fmt::print("{:<16}{} bits {}{}\n", "property", d.label(), bits,
                 d.kind == PropertyKind::kColor ? std::string(" ") + color_space_name(d.color_space) : "");
    }
    fmt::print("{:<16}{}\n", "payload_bytes", h.payload_bytes);
    fmt::print("{:<16}{}\n", "file_bytes", bytes->size());
    std::fflush(stdout);
  }

  Expected<DecodeResult> result = decode(all);
  if (!result) return result.status();
  const CostReport& cost = result->cost;
  const double file_bits = 8.0 * static_cast<double>(bytes->size());
  const uint64_t v = h.vertex_count;

  if (args.json) {
    JsonObject j;
    j.add("input", args.input);
    j.add("format_version", static_cast<unsigned>(h.format_version));
    j.add("position_bits", h.params.position_bits);
    j.add("split", split_mode_name(h.params.split));
    if (h.params.split == SplitMode::kData) {
      j.add("nmax", h.params.nmax);
      j.add("data_share", static_cast<uint64_t>(h.params.data_share));
    }
    j.add("order", refinement_order_name(h.params.order));
    if (h.params.order == RefinementOrder::kData) {
      j.add("order_gain", h.params.order_gain);
      j.add("order_step", h.params.order_step);
    }
    j.add("vertex_count", h.vertex_count);
    j.add("triangle_count", h.triangle_count);
    j.add_array("origin", {h.origin[0], h.origin[1], h.origin[2]});
    j.add("cube_size", h.cube_size);
    j.add("header_bytes", static_cast<uint64_t>(h.header_bytes));
    std::vector<std::string> labels;
    for (const PropertyDescriptor& d : h.properties) labels.push_back(d.label());
    j.add("properties", labels);
    j.add("payload_bytes", h.payload_bytes);
    j.add("file_bytes", static_cast<uint64_t>(bytes->size()));
    j.add("events", result->events);
    j.add("complete", result->complete);
    for (size_t p = 0; p < static_cast<size_t>(CostPart::kCount); ++p) {
      const auto part = static_cast<CostPart>(p);
      j.add(fmt::format("{}_bits", cost_part_name(part)), part_bits(cost, part));
      j.add(fmt::format("{}_bpv", cost_part_name(part)), bpv(part_bits(cost, part), v));
    }
    for (size_t p = 0; p < h.properties.size(); ++p) {
      j.add(h.properties[p].label() + "_bits", cost.property_bits[p]);
      j.add(h.properties[p].label() + "_bpv", bpv(cost.property_bits[p], v));
    }
    j.add("total_bits", cost.total());
    j.add("total_bpv", bpv(cost.total(), v));
    j.add("file_bpv", bpv(file_bits, v));
    fmt::print("{}", j.str());
    return Status::ok();
  }

  fmt::print("{:<16}{}{}\n", "events", result->events, result->complete ? " (complete)" : " (incomplete)");
  fmt::print("cost (information content of the decoded events, bpv over vertex_count):\n");
  for (size_t p = 0; p < static_cast<size_t>(CostPart::kCount); ++p) {
    const auto part = static_cast<CostPart>(p);
    fmt::print("  {:<14}{:>14.1f} bits {:>9.3f} bpv\n", cost_part_name(part), part_bits(cost, part),
               bpv(part_bits(cost, part), v));
  }
  for (size_t p = 0; p < h.properties.size(); ++p)
    fmt::print("  {:<14}{:>14.1f} bits {:>9.3f} bpv\n", h.properties[p].label(), cost.property_bits[p],
               bpv(cost.property_bits[p], v));
  fmt::print("  {:<14}{:>14.1f} bits {:>9.3f} bpv\n", "total", cost.total(), bpv(cost.total(), v));
  fmt::print("  {:<14}{:>14.1f} bits {:>9.3f} bpv\n", "file", file_bits, bpv(file_bits, v));
  return Status::ok();
}

Status run_sample(const SampleArgs& args) {
  Expected<SampleKind> kind = parse_sample_kind(args.kind);
  if (!kind) return kind.status();
  const Mesh mesh = make_sample(*kind, static_cast<size_t>(args.vertices));
  SALIENT_RETURN_IF_ERROR(validate(mesh));
  SALIENT_RETURN_IF_ERROR(write_file_atomic(args.output, write_ply(mesh, ply_encoding(args.ascii))));
  if (!args.quiet) {
    const std::vector<std::string> names = attribute_names(mesh);
    fmt::print("sample {}: {} vertices, {} faces{}{} -> {}\n", args.kind, mesh.vertex_count(), mesh.triangles.size(),
               names.empty() ? "" : ", attributes ", join(names), args.output);
  }
  return Status::ok();
}

namespace {

// What `convert --draco-compatible` does, and what `rd` feeds draco_encoder: Draco's PLY reader
// takes nx ny nz and red green blue alpha (uchar); it drops the rest.
void make_draco_compatible(Mesh& mesh) {
  std::vector<VertexAttribute> kept;
  for (VertexAttribute& a : mesh.attributes) {
    const bool normal = a.name == "nx" || a.name == "ny" || a.name == "nz";
    const bool colour = a.name == "red" || a.name == "green" || a.name == "blue" || a.name == "alpha";
    if (!normal && !colour) continue;
    if (colour && a.type != ScalarType::kUInt8) {
      for (double& v : a.values) v = std::round(std::clamp(v, 0.0, 1.0) * 255.0);
      a.type = ScalarType::kUInt8;
    }
    kept.push_back(std::move(a));
  }
  mesh.attributes = std::move(kept);
}

/// Removes the vertices no triangle uses, keeping the others in order; returns how many went.
size_t drop_unreferenced(Mesh& mesh) {
  const size_t n = mesh.vertex_count();
  std::vector<uint32_t> remap(n, 0);
  for (const Triangle& t : mesh.triangles)
    for (uint32_t v : t) remap[v] = 1;
  uint32_t kept = 0;
  for (size_t v = 0; v < n; ++v) {
    if (!remap[v]) continue;
    remap[v] = kept + 1;  // 1-based while compacting: 0 marks a dropped vertex
    mesh.positions[kept] = mesh.positions[v];
    for (VertexAttribute& a : mesh.attributes) a.values[kept] = a.values[v];
    ++kept;
  }
  mesh.positions.resize(kept);
  for (VertexAttribute& a : mesh.attributes) a.values.resize(kept);
  for (Triangle& t : mesh.triangles)
    for (uint32_t& v : t) v = remap[v] - 1;
  return n - kept;
}

}  // namespace

Status run_convert(const ConvertArgs& args) {
  Expected<Mesh> mesh = read_input_mesh(args.input, args.quiet);
  if (!mesh) return mesh.status();
  if (args.positions_only) mesh->attributes.clear();
  if (args.draco_compatible) make_draco_compatible(*mesh);
  const size_t dropped = args.drop_unreferenced ? drop_unreferenced(*mesh) : 0;
  if (dropped > 0 && !args.quiet) note(std::to_string(dropped) + " unreferenced vertices dropped");
  SALIENT_RETURN_IF_ERROR(
      write_file_atomic(args.output, write_ply(*mesh, ply_encoding(args.ascii), args.double_positions)));
  if (!args.quiet) {
    fmt::print("converted {} vertices, {} faces{}{} -> {}\n", mesh->vertex_count(), mesh->triangles.size(),
               mesh->attributes.empty() ? "" : ", attributes ", join(attribute_names(*mesh)), args.output);
  }
  return Status::ok();
}

namespace {


}  // namespace

Status run_eval(const EvalArgs& args) {
  EvalOptions options;
  options.samples = args.samples;
  options.seed = args.seed;
  options.views = args.views;
  options.image_size = args.image_size;
  options.keep_images = !args.views_png.empty();
  options.render_colors = !args.grey_views;
  SALIENT_RETURN_IF_ERROR(options.validate());

  Expected<Mesh> original = read_input_mesh(args.original, args.quiet);
  if (!original) return original.status();
  Expected<Mesh> lod = read_input_mesh(args.lod, args.quiet);
  if (!lod) return lod.status();

  Expected<EvalResult> result = evaluate(*original, *lod, options);
  if (!result) return result.status();
  const EvalResult& r = *result;

  if (!args.views_png.empty()) {
    if (r.views_rendered == 0) {
      if (!args.quiet) note(fmt::format("no views rendered (--views 0, or a mesh without faces): nothing written to {}",
                                        args.views_png));
    } else {
      // Every PNG is encoded before the first is written, so a failure leaves no files behind
      // except when the file system itself fails midway.
      std::vector<std::pair<std::string, std::vector<uint8_t>>> files;
      for (int v = 0; v < r.views_rendered; ++v) {
        for (const auto& [prefix, views] : {std::pair{"orig", &r.views_a}, std::pair{"lod", &r.views_b}}) {
          Expected<std::vector<uint8_t>> png = encode_png((*views)[static_cast<size_t>(v)]);
          if (!png) return png.status();
          const std::string name = fmt::format("{}_view{:02}.png", prefix, v);
          files.emplace_back((std::filesystem::path(args.views_png) / name).string(), std::move(*png));
        }
      }
      std::error_code ec;
      std::filesystem::create_directories(args.views_png, ec);
      if (ec) {
        return Status(StatusCode::kIo, fmt::format("{}: cannot create the folder: {}", args.views_png, ec.message()));
      }
      for (const auto& [path, bytes] : files) SALIENT_RETURN_IF_ERROR(write_file_atomic(path, bytes));
    }
  }

  if (args.json) {
    JsonObject j;
    j.add("original", args.original);
    j.add("lod", args.lod);
    j.add("original_vertices", static_cast<uint64_t>(original->vertex_count()));
    j.add("original_faces", static_cast<uint64_t>(original->triangles.size()));
    j.add("lod_vertices", static_cast<uint64_t>(lod->vertex_count()));
    j.add("lod_faces", static_cast<uint64_t>(lod->triangles.size()));
    j.add("diagonal", r.diagonal);
    j.add("hausdorff", r.hausdorff);
    j.add("rms", r.rms);
    j.add("hausdorff_abs", r.hausdorff_abs);
    j.add("rms_abs", r.rms_abs);
    j.add("hausdorff_forward", r.hausdorff_forward);
    j.add("hausdorff_backward", r.hausdorff_backward);
    j.add("rms_forward", r.rms_forward);
    j.add("rms_backward", r.rms_backward);
    j.add("color_dE", number_or_null(r.color_dE));
    j.add("color_dE_forward", number_or_null(r.color_dE_forward));
    j.add("color_dE_backward", number_or_null(r.color_dE_backward));
    j.add("psnr", number_or_null(r.psnr));
    j.add("ssim", number_or_null(r.ssim));
    j.add("samples", args.samples);
    j.add("seed", args.seed);
    j.add("views", r.views_rendered);
    j.add("image_size", args.image_size);
    fmt::print("{}", j.str());
  } else if (!args.quiet) {
    const std::string psnr = std::isinf(r.psnr) ? std::string("inf (identical)") : fmt::format("{:.2f} dB", r.psnr);
    const std::string views = r.views_rendered == 0 ? std::string("no views rendered")
                                                    : fmt::format("psnr {}, ssim {:.5f} over {} views", psnr, r.ssim,
                                                                  r.views_rendered);
    fmt::print("{} vs {}: hausdorff {:.6g}, rms {:.6g} of the bounding-box diagonal {:.6g} (absolute {:.6g}, {:.6g}); "
               "color_dE {}; {}\n",
               args.lod, args.original, r.hausdorff, r.rms, r.diagonal, r.hausdorff_abs, r.rms_abs,
               std::isnan(r.color_dE) ? std::string("n/a (no colours)") : fmt::format("{:.4g}", r.color_dE), views);
  }
  return Status::ok();
}

namespace {

// Draco's settings for the reference point of `salient rd`: the same -qp, its best level.
constexpr int kDracoLevel = 10;

// Runs `draco_encoder -i IN.ply -o OUT.drc -qp QP -cl 10` on the draco-compatible conversion of
// `mesh` in a temporary folder (removed afterwards), its output discarded. nullopt, with a note
// unless quiet, when draco_encoder is not on PATH or fails: the sweep goes on without it.
std::optional<DracoReference> run_draco(const Mesh& mesh, int position_bits, uint64_t vertex_count, bool quiet) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::string tmpl = (fs::temp_directory_path(ec) / "salient_rd_XXXXXX").string();
  if (ec || ::mkdtemp(tmpl.data()) == nullptr) {
    if (!quiet) note("no Draco reference: cannot create a temporary folder");
    return std::nullopt;
  }
  const fs::path dir = tmpl;
  const std::string in = (dir / "in.ply").string(), out = (dir / "out.drc").string();
  std::optional<DracoReference> reference;
  Mesh converted = mesh;
  make_draco_compatible(converted);
  if (write_file_atomic(in, write_ply(converted)).is_ok()) {
    const std::string qp = std::to_string(position_bits), cl = std::to_string(kDracoLevel);
    std::vector<std::string> argv_s = {"draco_encoder", "-i", in, "-o", out, "-qp", qp, "-cl", cl};
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, "draco_encoder", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    int wstatus = 0;
    if (spawned != 0) {
      if (!quiet) note("no Draco reference: draco_encoder is not on PATH");
    } else if (waitpid(pid, &wstatus, 0) != pid || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
      if (!quiet) note("no Draco reference: draco_encoder failed");
    } else {
      const uintmax_t size = fs::file_size(out, ec);
      if (!ec && size > 0) {
        reference = DracoReference{size, bpv(8.0 * static_cast<double>(size), vertex_count), position_bits, kDracoLevel};
      } else if (!quiet) {
        note("no Draco reference: draco_encoder wrote nothing");
      }
    }
  } else if (!quiet) {
    note("no Draco reference: cannot write its input");
  }
  fs::remove_all(dir, ec);
  return reference;
}

// A text bar on stderr, redrawn in place: "rd [#####.....]  3/14 middle: 2 bpv".
void progress_bar(size_t done, size_t total, const std::string& what) {
  constexpr size_t kWidth = 30;
  const size_t filled = total ? std::min(kWidth, kWidth * done / total) : kWidth;
  fmt::print(stderr, "\rrd [{}{}] {:>3}/{} {:<28}", std::string(filled, '#'), std::string(kWidth - filled, '.'), done,
             total, what);
  if (done >= total) fmt::print(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

Status run_rd(const RdArgs& args) {
  RdOptions options;
  options.splits.clear();
  for (const std::string& name : args.splits) {
    Expected<SplitMode> split = parse_split_mode(name);
    if (!split) return split.status();
    options.splits.push_back(*split);
  }
  Expected<std::optional<RefinementOrder>> order = parse_order(args.order);
  if (!order) return order.status();
  options.order = *order;
  options.rates = args.rates;
  options.params.position_bits = args.position_bits;
  Expected<ColorSpace> space = parse_color_space(args.color);
  if (!space) return space.status();
  options.params.properties.color = *space;
  options.params.nmax = args.nmax;
  options.params.data_share = args.data_share;
  Expected<std::vector<DriveTerm>> drive = parse_drive(args.drive);
  if (!drive) return drive.status();
  options.encoder.drive = std::move(*drive);
  // A scalar that drives the cut is also measured: its error per level (scalar_err).
  for (const DriveTerm& term : options.encoder.drive)
    if (term.kind == DriveTerm::Kind::kScalar && options.eval.scalar.empty()) options.eval.scalar = term.name;
  options.encoder.saliency_threshold = args.threshold;
  SALIENT_RETURN_IF_ERROR(options.encoder.validate());
  options.eval.samples = args.samples;
  options.reference = !args.no_reference;
  SALIENT_RETURN_IF_ERROR(options.validate());

  Expected<Mesh> mesh = read_input_mesh(args.input, args.quiet);
  if (!mesh) return mesh.status();

  bool bar_open = false;
  if (!args.quiet) {
    options.progress = [&bar_open](size_t done, size_t total, const std::string& what) {
      progress_bar(done, total, what);
      bar_open = done < total;
    };
  }
  Expected<RdResult> result = rd_sweep(*mesh, options);
  if (bar_open) fmt::print(stderr, "\n");  // the error line starts on a line of its own
  if (!result) return result.status();
  if (!args.no_draco) result->draco = run_draco(*mesh, args.position_bits, result->vertex_count, args.quiet);
  SALIENT_RETURN_IF_ERROR(write_rd_report(*result, args.output_dir));

  if (!args.quiet) {
    std::vector<std::string> streams;
    for (size_t s = 0; s < result->splits.size(); ++s)
      streams.push_back(fmt::format("{} {} bytes ({:.3f} bpv)", split_mode_name(result->splits[s]),
                                    result->stream_bytes[s],
                                    bpv(8.0 * static_cast<double>(result->stream_bytes[s]), result->vertex_count)));
    fmt::print("rd: {} levels measured; streams: {}{} -> {}/rd.csv, rd.json, rd_*.png, side_by_side_*.png\n",
               result->points.size(), join(streams),
               result->draco ? fmt::format("; draco -qp {} -cl {} {} bytes ({:.3f} bpv)", args.position_bits,
                                           kDracoLevel, result->draco->bytes, result->draco->bpv)
                             : std::string(),
               args.output_dir);
  }
  return Status::ok();
}

}  // namespace salient::cli
