// The subcommands of the `salient` CLI, apart from their command-line definitions (main.cpp).
//
// Contract: each run_* either does all its work and writes its output file atomically, or
// writes nothing and returns the Status that explains why. Messages for the user go to stderr
// (notes, progress) and stdout (one summary line, or one JSON object with --json).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "salient/metrics.h"
#include "salient/status.h"

namespace salient::cli {

struct EncodeArgs {
  std::string input;
  std::string output;
  int position_bits = 14;         // --qp (Draco's -qp)
  std::string split = "middle";   // --split
  std::string order = "auto";     // --order largest|data|auto (auto: data with --split data)
  std::optional<int> draco_level; // --cl: accepted for Draco users, has no effect
  std::string color = "luv";      // --color luv|rgb8
  std::string color_bits = "9,6,6";  // --color-bits L,u,v
  int normal_bits = 10;           // --qn
  std::vector<std::string> scalar_bits;  // --qs B and/or --qs NAME=B
  bool normals_as_directions = false;    // --normals-as-directions
  std::string drive;                     // --drive color[=W],normal[=W],scalar:NAME[=W]
  int nmax = 8;                          // --nmax
  uint32_t data_share = 8;               // --data-share
  double threshold = 2.0;                // --threshold
  bool quiet = false;             // only errors on stderr, nothing on stdout
  bool json = false;              // summary as one JSON object
};

struct DecodeArgs {
  std::string input;
  std::string output;
  std::optional<uint64_t> bytes;  // decode this prefix of the stream
  std::optional<double> bpv;      // or bpv × vertex_count / 8 bytes of it
  bool ascii = false;
  bool quiet = false;
  bool json = false;
};

struct InfoArgs {
  std::string input;
  bool json = false;
};

struct SampleArgs {
  std::string kind = "painted";
  uint64_t vertices = 20000;
  std::string output;
  bool ascii = false;
  bool quiet = false;
};

struct ConvertArgs {
  std::string input;
  std::string output;
  bool ascii = false;
  bool positions_only = false;    // drop every attribute
  bool draco_compatible = false;  // keep only what Draco's PLY reader takes, colours as uchar
  bool drop_unreferenced = false; // remove vertices no face uses (Draco's mesh coder drops them)
  bool double_positions = false;  // x y z as double (Draco reads float only)
  bool quiet = false;
};

struct EvalArgs {
  std::string original;                        // ORIG: the reference mesh
  std::string lod;                             // LOD: the mesh measured against it
  uint64_t samples = EvalOptions().samples;    // --samples: area samples per surface
  uint64_t seed = EvalOptions().seed;          // --seed
  int views = EvalOptions().views;             // --views: rendered views (0: none)
  int image_size = EvalOptions().image_size;   // --image-size
  std::string views_png;                       // --views-png DIR: write the views as PNG
  bool grey_views = false;                     // --grey-views: render both meshes grey
  bool quiet = false;
  bool json = false;
};

struct RdArgs {
  std::string input;
  std::string output_dir;                            // -o DIR
  std::vector<std::string> splits = {"middle"};      // --split a,b: one stream per split mode
  std::string order = "auto";                        // --order largest|data|auto
  std::vector<double> rates = {1, 2, 3, 4, 6, 8};    // --rates: bits per vertex of the full mesh
  int position_bits = 14;                            // --qp
  std::string color = "luv";                         // --color luv|rgb8
  std::string drive;                                 // --drive, as for encode
  int nmax = 8;                                      // --nmax
  uint32_t data_share = 8;                           // --data-share
  double threshold = 2.0;                            // --threshold
  uint64_t samples = EvalOptions().samples;          // --samples: area samples per surface
  bool no_draco = false;                             // --no-draco: skip draco_encoder
  bool no_reference = false;                         // --no-reference: no simplifier reference line
  bool quiet = false;                                // no progress bar, no summary
};

Status run_encode(const EncodeArgs& args);
Status run_decode(const DecodeArgs& args);
Status run_info(const InfoArgs& args);
Status run_sample(const SampleArgs& args);
Status run_convert(const ConvertArgs& args);
Status run_eval(const EvalArgs& args);
Status run_rd(const RdArgs& args);

}  // namespace salient::cli
