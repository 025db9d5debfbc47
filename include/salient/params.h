// Typed options: what is written to the stream (StreamParams) apart from encoder-only choices.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "salient/status.h"

namespace salient {

enum class SplitMode : uint8_t {
  kMiddle = 0,  // Gandoin–Devillers: middle cut across the longest side, inferred by the decoder
  kData = 1,    // the paper's data-driven cut (§3.1): the most salient of a cell's voxel planes
};

const char* split_mode_name(SplitMode mode);
Expected<SplitMode> parse_split_mode(const std::string& name);

/// Which cell the next event splits (docs/FORMAT.md §3).
enum class RefinementOrder : uint8_t {
  kLargest = 0,  // largest cell first (breadth-first for middle cuts)
  kData = 1,     // largest first, cells whose decoded properties contrast with their neighbours' earlier
};

const char* refinement_order_name(RefinementOrder order);

/// Where a level draws its nodes (docs/FORMAT.md §6.1): Taubin's smoothing, or that followed by
/// the thin-plate pass of §6.1.1. kAuto is the encoder's choice, never in a stream.
enum class Placement : uint8_t { kTaubin = 0, kThinPlate = 1, kAuto = 255 };
Expected<Placement> parse_placement(const std::string& name);
/// "auto" (StreamParams::kOrderReachAuto) or 0..31.
Expected<int> parse_order_reach(const std::string& text);
const char* placement_name(Placement placement);

/// Where a level draws the nodes of an open boundary (docs/FORMAT.md §6.1.2, §3.1.1): where
/// placement leaves them; or pushed out to the outline their vertices reach, with the outline's
/// cells ahead in the order (kPushed), or only its single vertices (kThin, for a surface that is
/// mostly outline). kAuto is the encoder's choice (pushed when the input has an edge of one face,
/// thin when an eighth of its vertices or more lie on such edges), never in a stream.
enum class Outline : uint8_t { kKept = 0, kPushed = 1, kThin = 2, kAuto = 255 };
Expected<Outline> parse_outline(const std::string& name);
const char* outline_name(Outline outline);

/// What property values a level draws at its nodes (docs/FORMAT.md §6.3): each cell's means
/// (kCell), or those moved along the neighbourhood's gradient to where the node is drawn
/// (kAtPlace). kAuto is the encoder's choice (the one whose levels, to first order, lie nearer
/// the input's values on two of its own levels), never in a stream.
enum class DrawnMeans : uint8_t { kCell = 0, kAtPlace = 1, kAuto = 255 };
Expected<DrawnMeans> parse_drawn_means(const std::string& name);
const char* drawn_means_name(DrawnMeans drawn);

/// The order a split mode takes unless told otherwise: data-driven with data-driven cuts.
inline RefinementOrder default_order(SplitMode split) {
  return split == SplitMode::kData ? RefinementOrder::kData : RefinementOrder::kLargest;
}
Expected<RefinementOrder> parse_refinement_order(const std::string& name);

/// How colours are quantized (docs/FORMAT.md §2.1).
enum class ColorSpace : uint8_t {
  kRgb8 = 0,  // 8 bits per channel: exact for 8-bit inputs
  kLuv = 1,   // CIE L*u*v* (sRGB, D65), the paper's 9/6/6 bits by default
};
const char* color_space_name(ColorSpace space);
Expected<ColorSpace> parse_color_space(const std::string& name);

/// The most bits per coordinate (StreamParams::position_bits) and per property component.
inline constexpr int kMaxPositionBits = 30;
inline constexpr int kMaxPropertyBits = 24;
/// The largest mean_slack (PropertyParams): shifts stay below 2^38, far from overflowing sums
/// of 2^32 vertices times 2^24.
inline constexpr int kMaxMeanSlack = 8;

/// How per-vertex properties are quantized; each attribute of the input becomes part of a
/// colour, a normal or a scalar property (nothing is dropped).
struct PropertyParams {
  // rgb8 by default: 8-bit colours come back exactly (as Draco returns them); kLuv on request.
  ColorSpace color = ColorSpace::kRgb8;
  std::array<int, 3> color_bits = {9, 6, 6};  // L, u, v (kLuv only)
  int normal_bits = 10;                       // per octahedral coordinate
  int scalar_bits = 16;
  std::map<std::string, int> scalar_bits_by_name;  // overrides, e.g. temperature=20
  // nx ny nz that are not unit vectors are kept as three scalars unless this says to code
  // their directions (lengths are then lost, as in Draco). Encoder-only: not in the stream.
  bool normals_as_directions = false;
  // How coarsely a level's property means are coded until their cells split again
  // (docs/FORMAT.md §5.6.1): 0 exact; m in 1..8 keeps a mean within 2^(m-3) grid units for
  // components of up to 10 bits; a property with wider components is written with m + 1 per
  // bit above 10 (at most kMaxMeanSlack), the same share of its range. The full decode is exact
  // either way. The default is measured in docs/RESULTS.md §4.
  int mean_slack = 3;

  Status validate() const;
};

/// Parameters that go into the stream header; the decoder needs all of them.
struct StreamParams {
  int position_bits = 14;  // bits per coordinate over the bounding cube (Draco's -qp)
  SplitMode split = SplitMode::kMiddle;
  int nmax = 8;  // kData: the most voxels per axis, N_max of paper §3.1 (2..16)
  // kData: only cells holding at least 1 / data_share of the vertices take data-driven cuts
  // (1..65536; docs/FORMAT.md §5.1); the default is measured in docs/RESULTS.md §4.
  uint32_t data_share = 8;
  // kData order: a node moves up to order_gain size buckets ahead (a quarter-octave of the
  // squared diagonal each), one for every order_step / 256 of a component's range by which its
  // mean differs from a neighbour's, times the property's order weight (docs/FORMAT.md §3.1).
  RefinementOrder order = RefinementOrder::kLargest;
  int order_gain = 8;   // 1..32
  int order_step = 16;  // 1..255 (measured in docs/RESULTS.md §4)
  // kData order: the weight, in sixteenths, of the bend of the coarse surface at a node (how far
  // its cell centre lies from its neighbours' mean, in cell diagonals): what `--drive
  // curvature` steers, since curvature itself is not in the stream. 0..255.
  int order_bend = 0;
  // kData order: how a contrast becomes a boost (docs/FORMAT.md §3.1). 0: the contrast in
  // steps is the boost; r in 1..31: a node is queued as a cell whose diagonal is the contrast
  // times 2^(B − r) grid units would be, when that is larger than its own. kOrderReachAuto:
  // the encoder takes kScalarOrderReach when only scalar fields drive, else 0 (measured in
  // docs/RESULTS.md §4).
  static constexpr int kOrderReachAuto = -1;
  static constexpr int kScalarOrderReach = 3;
  int order_reach = kOrderReachAuto;
  // Coded centroids (docs/FORMAT.md §5.7): a child of a split holding at least
  // centroid_threshold vertices gets the centroid of its vertices coded to 2^centroid_bits
  // slots per axis of its box, which the level of detail draws it at (§6.1). 0 = off.
  uint32_t centroid_threshold = 16;  // 0 or 2..2^28 (16 measured in docs/RESULTS.md §4)
  int centroid_bits = 3;             // 1..8
  // kAuto: the encoder draws a few of its own levels both ways and keeps the one whose nodes
  // lie nearer their vertices' centroids (docs/RESULTS.md §4).
  Placement placement = Placement::kAuto;
  Outline outline = Outline::kAuto;
  // With an outline (kPushed, kThin): a child of two or more vertices that holds vertices of the
  // input's outline gets the mean of those coded to 2^outline_bits slots per axis of its box,
  // where the level of detail draws it (docs/FORMAT.md §5.8). 0 = off.
  int outline_bits = 3;  // 0..8
  DrawnMeans drawn_means = DrawnMeans::kAuto;
  PropertyParams properties;

  Status validate() const;
};

/// Choices that only affect the encoder's work, never the meaning of the stream.
/// One property driving the data-driven cut, with its weight in equation 1 of the paper.
struct DriveTerm {
  // kCurvature: K_max computed from the input mesh (paper §4.3), never stored in the stream.
  enum class Kind : uint8_t { kColor, kNormal, kScalar, kCurvature } kind = Kind::kColor;
  std::string name;  // kScalar: the attribute's name
  double weight = 1;
};
/// Parses "color[=W],normal[=W],scalar:NAME[=W],curvature[=W]".
Expected<std::vector<DriveTerm>> parse_drive(const std::string& spec);

struct EncoderOptions {
  // Called now and then with the cells split so far and the vertex count they tend to (the
  // CLI draws a bar); empty: no calls.
  std::function<void(uint64_t done, uint64_t total)> progress;
  // kData: what drives the cut (empty: the colour, when there is one) and the saliency below
  // which the middle cut is kept (in just-noticeable units: 1 = ΔE 1 in L*u*v*, 1 degree of
  // normal, 1% of a scalar's range, 1% of the curvature's robust range).
  std::vector<DriveTerm> drive;
  double saliency_threshold = 2.0;
  // kData: encode three cut policies far enough to draw their levels at 2, 3 and 4 bits per
  // vertex, and keep the one whose levels lie nearest the driving values and the input's shape
  // (the product of two measures over the vertices: each one's drive metric against its cell's
  // mean, and its position against its cell's centroid): data-driven cuts in cells of at least 1 / data_share of the
  // vertices with saliency_threshold (as given), in cells of 1 / (4 × data_share), or none (the
  // data order alone). Another policy is kept only when it is 3% nearer (geometric mean over the
  // three levels). Colour borders on one mesh want the cuts, on another the cells they leave
  // regular (docs/RESULTS.md §4). Two encoders run side by side while the other two are tried.
  // Not with a curvature term in `drive` (no level draws curvature).
  // The CLI sets it unless --data-share or --threshold is given.
  bool choose_data_cuts = false;
  // Decode the finished stream and compare it with the encoder's own reconstruction (positions,
  // attributes, triangles) before returning it; a mismatch is kInternal and no stream is
  // returned. Costs about one decode; the tests and the encoder fuzzer turn it on.
  bool verify = false;

  Status validate() const;
};

/// Limits the decoder enforces before allocating anything (hostile input).
struct DecoderLimits {
  uint64_t max_vertices = 1ull << 28;
  uint64_t max_triangles = 1ull << 29;
};

}  // namespace salient
