// The `salient` command line: every flag, its default and its help are defined here, once
// (docs/style.md, "A declarative CLI"); the work is in commands.cpp.
//
// Exit codes: 0 success; 1 a command-line usage error (CLI11); otherwise
// salient::exit_code_for(status.code()), distinct for every error code (8, internal error, is a
// bug: tests/cli_test.sh and the odd-file corpus check no input reaches it). Every error is one line
// on stderr: "salient: error: <status>" or "salient: usage error: <what>".

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.h"
#include "salient/samples.h"
#include "salient/status.h"

#ifndef SALIENT_VERSION
#define SALIENT_VERSION "unknown"
#endif

namespace {

constexpr int kUsageExitCode = 1;

// Draco's tools spell multi-letter flags with one dash (-qp 14 -cl 10); CLI11 reserves one dash
// for single letters, so those spellings are rewritten to their long form before parsing.
std::vector<std::string> draco_style_to_long(int argc, char** argv) {
  std::vector<std::string> args;
  args.reserve(static_cast<size_t>(argc));
  for (int i = 0; i < argc; ++i) {
    std::string_view a = argv[i];
    if (i > 0 && (a == "-qp" || a == "-cl")) {
      args.push_back("-" + std::string(a));
    } else {
      args.emplace_back(a);
    }
  }
  return args;
}

int report(const salient::Status& status) {
  if (status.is_ok()) return 0;
  fmt::print(stderr, "salient: error: {}\n", status.to_string());
  return salient::exit_code_for(status.code());
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = salient::cli;

  CLI::App app{"salient: progressive, data-driven mesh compression (.spm streams)", "salient"};
  app.set_version_flag("--version", std::string("salient ") + SALIENT_VERSION);
  app.require_subcommand(1);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return fmt::format("salient: usage error: {} (see salient --help)\n", e.what());
  });

  // --- encode
  cli::EncodeArgs enc;
  CLI::App* encode = app.add_subcommand("encode", "Encode a PLY, OFF, OBJ, VTK or VTP mesh into a progressive .spm stream");
  encode->add_option("input,-i,--input", enc.input, "Input mesh (.ply, .off, .obj, .vtk, .vtp; - for standard input)")
      ->required();
  encode->add_option("-o,--output", enc.output, "Output stream (.spm; - for standard output)")->required();
  encode->add_option("--qp", enc.position_bits, "Bits per coordinate over the bounding cube (Draco's -qp)")
      ->capture_default_str();
  encode->add_option("--split", enc.split, "Split policy of the kd-tree")
      ->check(CLI::IsMember({"middle", "data"}))
      ->capture_default_str();
  encode->add_option("--order", enc.order,
                     "Refinement order: largest (largest cell first), data (cells whose properties contrast "
                     "with their neighbours' first, weighted as in --drive), auto (data with --split data)")
      ->check(CLI::IsMember({"auto", "largest", "data"}))
      ->capture_default_str();
  encode->add_option("--cl", enc.draco_level, "Draco's compression level; accepted and ignored")
      ->check(CLI::Range(0, 10));
  encode->add_option("--color", enc.color, "Colour quantization: rgb8 (exact for 8-bit) or luv (CIE L*u*v*, the paper's)")
      ->capture_default_str();
  CLI::Option* skip_opt = encode->add_option("--skip", enc.skip,
                                             "Attributes to leave out, comma-separated: names, or Draco's NORMAL, "
                                             "COLOR, GENERIC")
                              ->delimiter(',');
  encode->add_option("--keep", enc.keep, "The only attributes to code, comma-separated (names or NORMAL, COLOR, GENERIC)")
      ->delimiter(',')
      ->excludes(skip_opt);
  encode->add_option("--color-bits", enc.color_bits, "Bits of L, u and v with --color luv")->capture_default_str();
  encode->add_option("--qn", enc.normal_bits, "Bits per octahedral coordinate of normals")->capture_default_str();
  encode->add_option("--qs", enc.scalar_bits, "Bits of scalar properties: B for all, NAME=B for one (repeatable)");
  encode->add_option("--mean-slack", enc.mean_slack,
                     "How coarsely coarse levels' property means are coded: 0 exact, M in 1..8 within 2^(M-3) "
                     "units for components of up to 10 bits, M + 1 per bit above, at most 8 (the full decode "
                     "is exact)")
      ->capture_default_str();
  encode->add_option("--drive", enc.drive,
                     "With --split data: what drives the cut, color[=W],normal[=W],scalar:NAME[=W],curvature[=W] "
                     "(default: color; curvature is computed from the mesh, not stored)");
  encode->add_option("--nmax", enc.nmax, "With --split data: the most voxels per axis (N_max, 2..16)")->capture_default_str();
  encode->add_option("--data-share", enc.data_share,
                     "With --split data: data-driven cuts only in cells holding at least 1/K of the vertices "
                     "(unless it or --threshold is given, the encoder also tries 4K and no data-driven cut, and keeps "
                     "the policy whose 2-4 bpv levels lie nearest the driving values; not with curvature)")
      ->capture_default_str();
  encode->add_option("--centroid-threshold", enc.centroid_threshold,
                     "Code the centroid of every cell holding at least this many vertices (0 = off; FORMAT §5.7)")
      ->capture_default_str();
  encode->add_option("--centroid-bits", enc.centroid_bits, "Bits per axis of a coded centroid, relative to its cell (1..8)")
      ->capture_default_str();
  encode->add_option("--placement", enc.placement,
                     "Where coarse levels draw their vertices: auto (the encoder measures both), taubin, thin-plate "
                     "(FORMAT §6.1)")
      ->capture_default_str();
  encode->add_option("--outline", enc.outline,
                     "Where coarse levels draw the vertices of an open boundary: auto (pushed when the mesh has an "
                     "edge of one face; thin when an eighth of its vertices are on such edges), kept, pushed (pushed out, "
                     "and refined first: FORMAT §6.1.2, §3.1.1), thin (pushed, and only single vertices refined first)")
      ->capture_default_str();
  encode->add_option("--drawn-means", enc.drawn_means,
                     "What property values coarse levels draw: auto (the encoder measures both), cell (each cell's "
                     "means), at-place (moved along their neighbours' gradient to where the vertex is drawn; FORMAT "
                     "§6.3)")
      ->capture_default_str();
  encode->add_option("--outline-bits", enc.outline_bits,
                     "With an outline: bits per axis of the coded mean of a cell's outline vertices (0 = none, "
                     "1..8; FORMAT §5.8)")
      ->capture_default_str();
  encode->add_option("--order-gain", enc.order_gain,
                     "With the data order: the most size buckets a contrasting cell moves ahead (1..32; FORMAT §3.1)")
      ->capture_default_str();
  encode->add_option("--order-step", enc.order_step,
                     "With the data order: the contrast, in 256ths of a component's range, worth one bucket (1..255)")
      ->capture_default_str();
  encode->add_option("--order-reach", enc.order_reach,
                     "With the data order: auto (3 when only scalar fields drive, else 0), 0 (the contrast is the "
                     "boost) or r in 1..31 (a contrast of one step counts as a cell of 2^(B-r) grid units; FORMAT §3.1)")
      ->capture_default_str();
  encode->add_option("--threshold", enc.threshold,
                     "With --split data: saliency below which the middle cut is kept (1 = ΔE 1, 1 degree, 1% of a range)")
      ->capture_default_str();
  encode->add_flag("--normals-as-directions", enc.normals_as_directions,
                   "Code nx ny nz as unit normals even when they are not unit length (their lengths are lost)");
  encode->add_flag("-q,--quiet", enc.quiet, "Print errors only");
  encode->add_flag("--json", enc.json, "Print the summary as one JSON object");

  // --- decode
  cli::DecodeArgs dec;
  CLI::App* decode = app.add_subcommand("decode", "Decode a .spm stream, or a prefix of it, into a PLY, OBJ, glTF, "
                                                  "VTP or VTK mesh");
  decode->add_option("input,-i,--input", dec.input, "Input stream (.spm; - for standard input)")->required();
  decode->add_option("-o,--output", dec.output,
                     "Output mesh; the format by its extension (.ply, .obj, .gltf, .glb, .vtp, .vtk); - for standard "
                     "output (PLY unless --format)")
      ->required();
  decode->add_option("--format", dec.format, "Output format, whatever the extension: ply, obj, gltf, glb, vtp, vtk");
  decode->add_flag("--colors-uchar", dec.colors_uchar, "Write colours as uchar 0..255 whatever type they were read in");
  CLI::Option* bytes_opt =
      decode->add_option("--bytes", dec.bytes, "Use only the first N bytes of the stream")->check(CLI::NonNegativeNumber);
  CLI::Option* bpv_opt = decode->add_option("--bpv", dec.bpv,
                                            "Use only the first X × vertex_count / 8 bytes (X bits per vertex "
                                            "of the full mesh)")
                             ->check(CLI::NonNegativeNumber);
  bytes_opt->excludes(bpv_opt);
  decode->add_flag("--ascii", dec.ascii, "Write ASCII (PLY, VTK, VTP) instead of binary");
  decode->add_flag("-q,--quiet", dec.quiet, "Print errors only");
  decode->add_flag("--json", dec.json, "Print the summary as one JSON object");

  // --- info
  cli::InfoArgs inf;
  CLI::App* info = app.add_subcommand("info", "Print the header fields of a .spm stream and where its bits went");
  info->add_option("input,-i,--input", inf.input, "Input stream (.spm; - for standard input)")->required();
  info->add_flag("--json", inf.json, "Print one JSON object");

  // --- sample
  cli::SampleArgs smp;
  CLI::App* sample = app.add_subcommand("sample", "Write a generated sample mesh as PLY");
  sample->add_option("--kind", smp.kind, "What to generate")
      ->check(CLI::IsMember(salient::sample_kind_names()))
      ->capture_default_str();
  sample->add_option("--vertices", smp.vertices, "Approximate vertex count")
      ->check(CLI::Range(uint64_t{1}, uint64_t{100000000}))
      ->capture_default_str();
  sample->add_option("-o,--output", smp.output, "Output mesh (.ply)")->required();
  sample->add_flag("--ascii", smp.ascii, "Write ASCII PLY instead of binary");
  sample->add_flag("-q,--quiet", smp.quiet, "Print errors only");

  // --- convert
  cli::ConvertArgs cnv;
  CLI::App* convert = app.add_subcommand("convert", "Read a PLY, OFF, OBJ, VTK or VTP mesh and write it as PLY, OBJ, "
                                                    "glTF, VTP or VTK");
  convert->add_option("input,-i,--input", cnv.input, "Input mesh (.ply, .off, .obj, .vtk, .vtp; - for standard input)")
      ->required();
  convert->add_option("-o,--output", cnv.output,
                      "Output mesh; the format by its extension (.ply, .obj, .gltf, .glb, .vtp, .vtk); - for standard "
                      "output (PLY unless --format)")
      ->required();
  convert->add_option("--format", cnv.format, "Output format, whatever the extension: ply, obj, gltf, glb, vtp, vtk");
  convert->add_flag("--colors-uchar", cnv.colors_uchar, "Write colours as uchar 0..255 whatever type they were read in");
  convert->add_flag("--ascii", cnv.ascii, "Write ASCII (PLY, VTK, VTP) instead of binary");
  convert->add_flag("--positions-only", cnv.positions_only, "Drop every vertex attribute");
  convert->add_flag("--draco-compatible", cnv.draco_compatible,
                    "Keep only normals and colours, colours as uchar (what draco_encoder reads from PLY)");
  convert->add_flag("--drop-unreferenced", cnv.drop_unreferenced,
                    "Remove the vertices no face uses (draco_encoder drops them; salient keeps them)");
  convert->add_flag("--double", cnv.double_positions, "Write x y z as double (Draco reads float only)");
  convert->add_flag("-q,--quiet", cnv.quiet, "Print errors only");

  // --- eval
  cli::EvalArgs evl;
  CLI::App* eval = app.add_subcommand("eval", "Measure a mesh against an original: Hausdorff and RMS distance, "
                                              "colour ΔE, PSNR and SSIM of rendered views");
  eval->add_option("original", evl.original, "Original mesh (ORIG; distances are relative to its bounding box)")
      ->required();
  eval->add_option("lod", evl.lod, "Mesh to measure (LOD), for example a decoded prefix")->required();
  eval->add_option("--samples", evl.samples, "Points sampled by area on each surface")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1000000000}))
      ->capture_default_str();
  eval->add_option("--seed", evl.seed, "Seed of the sampling")->capture_default_str();
  eval->add_option("--views", evl.views, "Rendered views (6 axis views, then 4 diagonals; 0 for none)")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  eval->add_option("--image-size", evl.image_size, "Width and height of each view in pixels")
      ->check(CLI::Range(16, 4096))
      ->capture_default_str();
  eval->add_option("--views-png", evl.views_png, "Write the rendered views as PNG files into this folder");
  eval->add_flag("--grey-views", evl.grey_views, "Render both meshes grey: the views compare shape only");
  eval->add_flag("-q,--quiet", evl.quiet, "Print errors only");
  eval->add_flag("--json", evl.json, "Print the results as one JSON object");

  // --- rd
  cli::RdArgs rda;
  // CLI11's PositiveNumber would print its range up to DBL_MAX in full; this says it plainly.
  const CLI::Validator positive_rate(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end == nullptr || *end != '\0' || !std::isfinite(v) || v <= 0)
          return "a rate is a positive number of bits per vertex, not '" + text + "'";
        return {};
      },
      "RATE>0");
  CLI::App* rd = app.add_subcommand("rd", "Rate–distortion sweep: decode prefixes at several rates per split mode, "
                                          "measure them, write rd.csv, rd.json, plots and side-by-side pictures");
  rd->add_option("input,-i,--input", rda.input, "Input mesh (.ply, .off, .obj, .vtk, .vtp)")->required();
  rd->add_option("-o,--output", rda.output_dir, "Output folder (created if needed)")->required();
  rd->add_option("--split", rda.splits, "Split modes to compare, comma-separated (one stream each)")
      ->delimiter(',')
      ->capture_default_str();
  rd->add_option("--rates", rda.rates, "Rates in bits per vertex of the full mesh, comma-separated (plus the full stream)")
      ->delimiter(',')
      ->check(positive_rate)
      ->capture_default_str();
  rd->add_option("--qp", rda.position_bits, "Bits per coordinate over the bounding cube (Draco's -qp)")
      ->capture_default_str();
  rd->add_option("--color", rda.color, "Colour quantization: rgb8 or luv")->capture_default_str();
  rd->add_option("--mean-slack", rda.mean_slack, "As for encode")->capture_default_str();
  CLI::Option* rd_skip = rd->add_option("--skip", rda.skip, "As for encode: attributes left out of every stream")
                             ->delimiter(',');
  rd->add_option("--keep", rda.keep, "As for encode: the only attributes coded (and measured)")
      ->delimiter(',')
      ->excludes(rd_skip);
  rd->add_option("--order", rda.order, "Refinement order of every stream: largest, data, auto (as for encode)")
      ->check(CLI::IsMember({"auto", "largest", "data"}))
      ->capture_default_str();
  rd->add_option("--drive", rda.drive, "With --split data: what drives the cut, as for encode (default: color)");
  rd->add_option("--nmax", rda.nmax, "With --split data: the most voxels per axis (N_max, 2..16)")->capture_default_str();
  rd->add_option("--data-share", rda.data_share,
                 "With --split data: data-driven cuts only in cells holding at least 1/K of the vertices")
      ->capture_default_str();
  rd->add_option("--centroid-threshold", rda.centroid_threshold,
                 "Code the centroid of every cell holding at least this many vertices (0 = off), as for encode")
      ->capture_default_str();
  rd->add_option("--placement", rda.placement, "As for encode")->capture_default_str();
  rd->add_option("--outline", rda.outline, "As for encode")->capture_default_str();
  rd->add_option("--outline-bits", rda.outline_bits, "As for encode")->capture_default_str();
  rd->add_option("--drawn-means", rda.drawn_means, "As for encode")->capture_default_str();
  rd->add_option("--centroid-bits", rda.centroid_bits, "Bits per axis of a coded centroid (1..8), as for encode")
      ->capture_default_str();
  rd->add_option("--order-gain", rda.order_gain, "As for encode")->capture_default_str();
  rd->add_option("--order-step", rda.order_step, "As for encode")->capture_default_str();
  rd->add_option("--order-reach", rda.order_reach, "As for encode")->capture_default_str();
  rd->add_option("--threshold", rda.threshold, "With --split data: saliency below which the middle cut is kept")
      ->capture_default_str();
  rd->add_option("--samples", rda.samples, "Points sampled by area on each surface, per level")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1000000000}))
      ->capture_default_str();
  rd->add_flag("--no-draco", rda.no_draco, "Do not run draco_encoder for a reference size");
  rd->add_flag("--no-reference", rda.no_reference,
               "Do not simplify the input (meshopt_simplify) to each level's vertex count as a reference");
  rd->add_flag("-q,--quiet", rda.quiet, "Print errors only (no progress bar)");

  std::vector<std::string> args = draco_style_to_long(argc, argv);
  std::vector<char*> cargs;
  cargs.reserve(args.size());
  for (std::string& a : args) cargs.push_back(a.data());

  try {
    app.parse(static_cast<int>(cargs.size()), cargs.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version (code 0) or the one-line usage error
    return code == 0 ? 0 : kUsageExitCode;
  }
  // A cut policy the user names is used as named; otherwise the encoder chooses (EncoderOptions).
  enc.choose_data_cuts = encode->count("--data-share") == 0 && encode->count("--threshold") == 0;
  rda.choose_data_cuts = rd->count("--data-share") == 0 && rd->count("--threshold") == 0;

  try {
    if (encode->parsed()) return report(cli::run_encode(enc));
    if (decode->parsed()) return report(cli::run_decode(dec));
    if (info->parsed()) return report(cli::run_info(inf));
    if (sample->parsed()) return report(cli::run_sample(smp));
    if (convert->parsed()) return report(cli::run_convert(cnv));
    if (eval->parsed()) return report(cli::run_eval(evl));
    if (rd->parsed()) return report(cli::run_rd(rda));
  } catch (const std::bad_alloc&) {
    return report(salient::Status(salient::StatusCode::kLimitExceeded, "out of memory"));
  } catch (const std::exception& e) {
    // Not expected: the library reports failures as Status. Still one line and non-zero.
    return report(salient::Status(salient::StatusCode::kInternal, e.what()));
  }
  return kUsageExitCode;
}
