// The subcommands of the `salient` CLI, apart from their command-line definitions (main.cpp).
//
// Contract: each run_* either does all its work and writes its output file atomically, or
// writes nothing and returns the Status that explains why. Messages for the user go to stderr
// (notes, progress) and stdout (one summary line, or one JSON object with --json).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "salient/metrics.h"
#include "salient/params.h"
#include "salient/rd.h"
#include "salient/status.h"

namespace salient::cli {

/// "9,6,6": colour bits as --color-bits spells them.
inline std::string color_bits_text(const std::array<int, 3>& bits) {
  return std::to_string(bits[0]) + "," + std::to_string(bits[1]) + "," + std::to_string(bits[2]);
}

/// The names of split modes, as --split spells them.
inline std::vector<std::string> split_mode_names(const std::vector<SplitMode>& modes) {
  std::vector<std::string> names;
  for (SplitMode m : modes) names.push_back(split_mode_name(m));
  return names;
}

// The defaults of the flags are the option structs' own (include/salient/params.h).

struct EncodeArgs {
  std::string input;
  std::string output;
  int position_bits = StreamParams{}.position_bits;                  // --qp (Draco's -qp)
  std::string split = split_mode_name(StreamParams{}.split);         // --split
  std::string order = "auto";  // --order largest|data|auto (auto: data with --split data)
  std::optional<int> draco_level;  // --cl: accepted for Draco users, has no effect
  std::string color = color_space_name(PropertyParams{}.color);      // --color rgb8|luv (rgb8: 8-bit colours come back exactly)
  std::string color_bits = color_bits_text(PropertyParams{}.color_bits);  // --color-bits L,u,v
  std::vector<std::string> skip;  // --skip NAME,...: attributes left out (Draco: NORMAL, COLOR, GENERIC)
  std::vector<std::string> keep;  // --keep NAME,...: the only attributes coded
  int normal_bits = PropertyParams{}.normal_bits;                    // --qn
  std::vector<std::string> scalar_bits;                              // --qs B and/or --qs NAME=B
  bool normals_as_directions = PropertyParams{}.normals_as_directions;  // --normals-as-directions
  int mean_slack = PropertyParams{}.mean_slack;                      // --mean-slack
  std::string drive;  // --drive color[=W],normal[=W],scalar:NAME[=W]
  int nmax = StreamParams{}.nmax;                                    // --nmax
  uint32_t data_share = StreamParams{}.data_share;                   // --data-share
  uint32_t centroid_threshold = StreamParams{}.centroid_threshold;   // --centroid-threshold
  int centroid_bits = StreamParams{}.centroid_bits;                  // --centroid-bits
  std::string placement = "auto";                                    // --placement
  std::string drawn_means = "auto";                                  // --drawn-means
  std::string outline = "auto";                                      // --outline
  int outline_bits = StreamParams{}.outline_bits;                    // --outline-bits
  int order_gain = StreamParams{}.order_gain;                        // --order-gain
  int order_step = StreamParams{}.order_step;                        // --order-step
  std::string order_reach = "auto";                                  // --order-reach
  double threshold = EncoderOptions{}.saliency_threshold;            // --threshold
  bool choose_data_cuts = true;  // neither --data-share nor --threshold given
  bool quiet = false;             // only errors on stderr, nothing on stdout
  bool json = false;              // summary as one JSON object
};

struct DecodeArgs {
  std::string input;
  std::string output;
  std::optional<uint64_t> bytes;  // decode this prefix of the stream
  std::optional<double> bpv;      // or bpv × vertex_count / 8 bytes of it
  std::string format;             // --format: ply|obj|gltf|glb|vtp|vtk (default: the extension)
  bool ascii = false;
  bool colors_uchar = false;      // --colors-uchar: colour channels as uchar 0..255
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
  std::string format;             // --format, as for decode
  bool ascii = false;
  bool colors_uchar = false;      // --colors-uchar, as for decode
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
  std::vector<std::string> splits = split_mode_names(RdOptions{}.splits);  // --split a,b: one stream each
  std::string order = "auto";                        // --order largest|data|auto
  std::vector<double> rates = RdOptions{}.rates;     // --rates: bits per vertex of the full mesh
  int position_bits = StreamParams{}.position_bits;  // --qp
  std::string color = color_space_name(PropertyParams{}.color);  // --color luv|rgb8
  int mean_slack = PropertyParams{}.mean_slack;      // --mean-slack
  // --skip / --keep, as for encode: a comparison of the same content, such as the colours alone
  // against a coder of positions and colours (docs/RESULTS.md §4).
  std::vector<std::string> skip, keep;
  std::string drive;                                 // --drive, as for encode
  int nmax = StreamParams{}.nmax;                    // --nmax
  uint32_t data_share = StreamParams{}.data_share;   // --data-share
  uint32_t centroid_threshold = StreamParams{}.centroid_threshold;  // --centroid-threshold
  int centroid_bits = StreamParams{}.centroid_bits;  // --centroid-bits
  std::string placement = "auto";                    // --placement
  std::string drawn_means = "auto";                  // --drawn-means
  std::string outline = "auto";                      // --outline
  int outline_bits = StreamParams{}.outline_bits;    // --outline-bits
  int order_gain = StreamParams{}.order_gain;        // --order-gain
  int order_step = StreamParams{}.order_step;        // --order-step
  std::string order_reach = "auto";                  // --order-reach
  double threshold = EncoderOptions{}.saliency_threshold;  // --threshold
  bool choose_data_cuts = true;  // neither --data-share nor --threshold given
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
