#include "commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "attribute_select.h"
#include "cli_util.h"
#include "draco.h"
#include "json_writer.h"
#include "output_format.h"
#include "progress.h"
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

// Inputs at least this large get a progress bar while encoding or decoding (progress_wanted).
constexpr size_t kProgressVertices = 100000;

std::vector<std::string> attribute_names(const Mesh& mesh) {
  std::vector<std::string> names;
  names.reserve(mesh.attributes.size());
  for (const VertexAttribute& a : mesh.attributes) names.push_back(a.name);
  return names;
}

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
  p.mean_slack = args.mean_slack;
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
  params.centroid_threshold = args.centroid_threshold;
  params.centroid_bits = args.centroid_bits;
  Expected<Placement> placement = parse_placement(args.placement);
  if (!placement) return placement.status();
  params.placement = *placement;
  Expected<Outline> outline = parse_outline(args.outline);
  if (!outline) return outline.status();
  params.outline = *outline;
  Expected<DrawnMeans> drawn = parse_drawn_means(args.drawn_means);
  if (!drawn) return drawn.status();
  params.drawn_means = *drawn;
  params.outline_bits = args.outline_bits;
  params.order_gain = args.order_gain;
  params.order_step = args.order_step;
  Expected<int> reach = parse_order_reach(args.order_reach);
  if (!reach) return reach.status();
  params.order_reach = *reach;
  SALIENT_RETURN_IF_ERROR(parse_property_params(args, params.properties));
  SALIENT_RETURN_IF_ERROR(params.validate());

  Expected<Mesh> mesh = read_input_mesh(args.input, args.quiet);
  if (!mesh) return mesh.status();
  Expected<std::vector<std::string>> skipped = select_attributes(*mesh, args.skip, args.keep);
  if (!skipped) return skipped.status();

  if (!args.quiet) {
    if (!skipped->empty()) note("left out of the stream: " + join(*skipped));
    if (args.draco_level) note(fmt::format("-cl {} has no effect: salient has one compression level", *args.draco_level));
  }

  EncoderOptions options;
  if (progress_wanted(args.quiet) && mesh->vertex_count() >= kProgressVertices)
    options.progress = [](uint64_t done, uint64_t total) {
      draw_progress_bar("encode", done, total, fmt::format("{}/{} cells", done, total));
    };
  Expected<std::vector<DriveTerm>> drive = parse_drive(args.drive);
  if (!drive) return drive.status();
  options.drive = std::move(*drive);
  options.saliency_threshold = args.threshold;
  options.choose_data_cuts = args.choose_data_cuts;
  SALIENT_RETURN_IF_ERROR(options.validate());

  Expected<EncodeResult> result = encode(*mesh, params, options);
  if (!result) return result.status();
  SALIENT_RETURN_IF_ERROR(write_bytes_output(args.output, result->bytes));

  FILE* summary = summary_stream(args.output);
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
    if (params.split == SplitMode::kData) {
      j.add("data_cuts", result->data_cuts ? fmt::format("1/{}", header.params.data_share) : std::string("none"));
      j.add("data_cuts_chosen", result->data_cuts_chosen);
    }
    j.add("isolated_vertices", header.isolated_count);
    for (size_t p = 0; p < header.properties.size(); ++p)
      j.add(header.properties[p].label() + "_bpv", bpv(cost.property_bits[p], vertices));
    fmt::print(summary, "{}", j.str());
  } else if (!args.quiet) {
    fmt::print(summary, "encoded {} vertices, {} faces into {} bytes: {:.3f} bpv (geometry {:.3f}, connectivity {:.3f}, "
               "orientation {:.3f}) -> {}\n",
               vertices, faces, bytes, bpv(8.0 * static_cast<double>(bytes), vertices),
               bpv(part_bits(cost, CostPart::kGeometry), vertices),
               bpv(part_bits(cost, CostPart::kConnectivity), vertices),
               bpv(part_bits(cost, CostPart::kOrientation), vertices), args.output);
    const StreamHeader header = *read_header(result->bytes);
    if (result->data_cuts_chosen)
      note(fmt::format("{}{}", result->data_cuts ? fmt::format("data-driven cuts in cells of at least 1/{} of the vertices",
                                                                header.params.data_share)
                                                  : std::string("no data-driven cut: the data order alone"),
                       " (the encoder's choice: its 2-4 bpv levels measured nearest the driving values; "
                       "--data-share or --threshold sets it)"));
    if (header.isolated_count > 0)
      note(fmt::format("{} of {} vertices are used by no face: coded after the surface, in a tree of their own "
                       "(docs/FORMAT.md §3.2)",
                       header.isolated_count, vertices));
    for (size_t p = 0; p < header.properties.size(); ++p) {
      const PropertyDescriptor& d = header.properties[p];
      fmt::print(summary, "  {}: {:.3f} bpv\n", d.label(), bpv(cost.property_bits[p], vertices));
      if (d.kind == PropertyKind::kColor && d.color_space == ColorSpace::kRgb8)
        for (const SourceAttribute& src : d.sources)
          if (src.type != ScalarType::kUInt8)
            note(fmt::format("'{}' is {}: coded with 8 bits (--color rgb8; --color luv codes it in CIE L*u*v*)", src.name,
                             ply_type_name(src.type)));
      if (d.kind == PropertyKind::kScalar && d.sources[0].name == "nx")
        note("nx ny nz are not unit vectors: kept as three scalars (--normals-as-directions codes their directions)");
    }
  }
  return Status::ok();
}

Status run_decode(const DecodeArgs& args) {
  Expected<WriteOptions> write_options =
      mesh_output_options(args.output, args.format, args.ascii, args.colors_uchar);
  if (!write_options) return write_options.status();
  Expected<std::vector<uint8_t>> bytes = read_input_bytes(args.input);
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

  if (progress_wanted(args.quiet) && header->vertex_count >= kProgressVertices)
    options.progress = [](uint64_t done, uint64_t total) {
      draw_progress_bar("decode", done, total, fmt::format("{}/{} bytes", done, total));
    };
  Expected<DecodeResult> result = decode(all, options);
  if (!result) return result.status();
  const MeshSource& mesh = *result->source;
  SALIENT_RETURN_IF_ERROR(write_mesh_output(args.output, mesh, *write_options, args.quiet));
  FILE* summary = summary_stream(args.output);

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
    fmt::print(summary, "{}", j.str());
  } else if (!args.quiet) {
    fmt::print(summary, "decoded {} of {} vertices, {} faces from {} of {} bytes ({:.3f} bpv), {} events, {} -> {}\n",
               mesh.vertex_count(), full_vertices, mesh.triangle_count(), result->bytes_used,
               bytes->size(), bpv(8.0 * static_cast<double>(result->bytes_used), full_vertices), result->events,
               result->complete ? "complete" : "partial", args.output);
  }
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

Status run_convert(const ConvertArgs& args) {
  Expected<WriteOptions> write_options =
      mesh_output_options(args.output, args.format, args.ascii, args.colors_uchar);
  if (!write_options) return write_options.status();
  write_options->double_positions = args.double_positions;
  Expected<Mesh> mesh = read_input_mesh(args.input, args.quiet);
  if (!mesh) return mesh.status();
  if (args.positions_only) mesh->attributes.clear();
  if (args.draco_compatible) make_draco_compatible(*mesh);
  const size_t dropped = args.drop_unreferenced ? drop_unreferenced(*mesh) : 0;
  if (dropped > 0 && !args.quiet) note(std::to_string(dropped) + " unreferenced vertices dropped");
  SALIENT_RETURN_IF_ERROR(write_mesh_output(args.output, *as_source(*mesh), *write_options, args.quiet));
  if (!args.quiet) {
    fmt::print(summary_stream(args.output), "converted {} vertices, {} faces{}{} -> {}\n", mesh->vertex_count(), mesh->triangles.size(),
               mesh->attributes.empty() ? "" : ", attributes ", join(attribute_names(*mesh)), args.output);
  }
  return Status::ok();
}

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
    j.add("dark_triangles", r.dark_triangles);
    j.add("dark_area", r.dark_area);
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
    if (r.dark_triangles > 0)
      note(fmt::format("{} of {} triangles ({:.2f}% of the area) are wound against the surface around them: drawn "
                       "dark with smooth normals, dropped where back faces are culled",
                       r.dark_triangles, lod->triangles.size(), 100 * r.dark_area));
  }
  return Status::ok();
}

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
  options.params.properties.mean_slack = args.mean_slack;
  options.params.nmax = args.nmax;
  options.params.data_share = args.data_share;
  options.params.centroid_threshold = args.centroid_threshold;
  options.params.centroid_bits = args.centroid_bits;
  Expected<Placement> placement = parse_placement(args.placement);
  if (!placement) return placement.status();
  options.params.placement = *placement;
  Expected<Outline> outline = parse_outline(args.outline);
  if (!outline) return outline.status();
  options.params.outline = *outline;
  Expected<DrawnMeans> drawn = parse_drawn_means(args.drawn_means);
  if (!drawn) return drawn.status();
  options.params.drawn_means = *drawn;
  options.params.outline_bits = args.outline_bits;
  options.params.order_gain = args.order_gain;
  options.params.order_step = args.order_step;
  Expected<int> reach = parse_order_reach(args.order_reach);
  if (!reach) return reach.status();
  options.params.order_reach = *reach;
  Expected<std::vector<DriveTerm>> drive = parse_drive(args.drive);
  if (!drive) return drive.status();
  options.encoder.drive = std::move(*drive);
  // A scalar that drives the cut is also measured: its error per level (scalar_err).
  for (const DriveTerm& term : options.encoder.drive)
    if (term.kind == DriveTerm::Kind::kScalar && options.eval.scalar.empty()) options.eval.scalar = term.name;
  options.encoder.saliency_threshold = args.threshold;
  options.encoder.choose_data_cuts = args.choose_data_cuts;
  SALIENT_RETURN_IF_ERROR(options.encoder.validate());
  options.eval.samples = args.samples;
  options.reference = !args.no_reference;
  SALIENT_RETURN_IF_ERROR(options.validate());

  Expected<Mesh> mesh = read_input_mesh(args.input, args.quiet);
  if (!mesh) return mesh.status();
  Expected<std::vector<std::string>> skipped = select_attributes(*mesh, args.skip, args.keep);
  if (!skipped) return skipped.status();
  if (!args.quiet && !skipped->empty()) note("left out of every stream and of the measures: " + join(*skipped));

  bool bar_open = false;
  if (!args.quiet) {
    options.progress = [&bar_open](size_t done, size_t total, const std::string& what) {
      draw_progress_bar("rd", done, total, fmt::format("{:>3}/{} {}", done, total, what));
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
