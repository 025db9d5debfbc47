// The encoder's kd-tree walk (encoder only): partitions the quantized vertices cell by cell,
// derives the true connectivity of every split from the input triangles, and codes it through
// the shared event coder. Also gives the encoder's own reconstruction after any number of
// events, computed from the input alone, which the tests compare with the decoder's output.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "complex/complex.h"
#include "codec/connectivity_coder.h"
#include "codec/split_models.h"
#include "entropy/range_encoder.h"
#include "kdtree/saliency.h"
#include "kdtree/traversal.h"
#include "properties/property_coder.h"
#include "salient/encoder.h"
#include "salient/mesh.h"
#include "salient/stream_info.h"

namespace salient::codec {

class KdEncoder {
 public:
  /// Quantizes `mesh` and prepares the walk; fails on an invalid mesh or one over the limits.
  Status prepare(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options = {});

  /// Codes up to `max_events` further events; returns the number coded.
  uint64_t run(entropy::RangeEncoder& enc, uint64_t max_events,
              const std::function<void(uint64_t, uint64_t)>& progress = nullptr);

  const StreamHeader& header() const { return header_; }
  uint64_t dropped_triangles() const { return dropped_; }
  const Complex& complex() const { return cx_; }
  /// How far the level after the events run so far is from the values that drive the data order
  /// and cut: over every vertex, the weighted distance of its drive metric from the mean of its
  /// node's vertices', per vertex (cut_choice.cpp).
  double drive_dispersion() const;
  /// The same for the shape: each vertex's distance from its node's vertices' centroid, in grid
  /// units, per vertex (cut_choice.cpp).
  double position_dispersion() const;
  /// The node (cell) holding input vertex `v` after the events run so far.
  NodeId vertex_node(uint32_t v) const { return vnode_[internal_of_[v]]; }

  /// The image of the input under the current cells: one vertex per node (placed as the decoder
  /// places it: with Placement::kAuto, as Taubin's until the walk has ended and chosen), each
  /// input triangle whose corners lie in three cells once per orientation. Independent of the
  /// connectivity coder.
  Mesh image_mesh() const;

 private:
  /// The encoder's side of the event skeleton (event.h).
  struct Side;
  /// Groups the vertices of `c` by `cut`, the first child's first; returns their count.
  uint32_t partition(NodeId c, const kdtree::Cut& cut);
  /// The truth of a split of `c` into `c` and `c2`: its connectivity and the first child's
  /// property sums, into d_; the vertices of the second child move to c2.
  void derive_split(NodeId c, NodeId c2, uint32_t n1);
  /// The data-driven choice for a cell: axis symbol (3 = middle) and plane index.
  std::pair<int, int> choose_plane(NodeId c);
  /// Renumbers the vertices (qpos_, tris_, curvature_) in Morton order of their grid points,
  /// into internal_of_: every array below is indexed by the internal number.
  void renumber_spatially();
  Status prepare_drive(const EncoderOptions& options);
  /// The curvature drive's metric per vertex, into curvature_ (encoder only, never stored).
  Status compute_curvature(const Mesh& mesh);
  static std::vector<DriveTerm> drive_terms(const EncoderOptions& options);
  Expected<size_t> drive_property(const DriveTerm& t) const;  // the coded property a term names
  Status prepare_order(const EncoderOptions& options);
  void derive_truth(NodeId c, NodeId c2, uint32_t begin, uint32_t end);
  /// Placement::kAuto or DrawnMeans::kAuto (placement_choice.cpp): draws the current level both
  /// ways (§6.1) and adds, for each, the squared distances of its nodes from their vertices'
  /// centroids, how far its normals turn from the input's (shading_error), and with each the
  /// errors of both kinds of drawn means (§6.3).
  void measure_placement();
  /// Once the walk has ended, puts the placement and the drawn means that measured nearer into
  /// the header.
  void choose_placement();
  /// For measure_placement: adds to `error` the errors of the level drawn at `placed` with either
  /// kind of drawn means, over the nodes' vertices (placement_choice.cpp).
  void measure_drawn_means(const std::vector<int64_t>& placed, std::array<double, 2>& error) const;
  /// For measure_placement (placement_choice.cpp): per node, its vertices' input face normals
  /// summed; and a drawn level's shading error against them.
  std::vector<std::array<double, 3>> input_normals() const;
  double shading_error(const std::vector<int64_t>& placed, const std::vector<std::array<double, 3>>& input,
                       const std::vector<double>& count) const;
  /// Over every vertex, the distance of value(v) (three numbers) from the mean of its node's
  /// vertices', per vertex (cut_choice.cpp, its only user).
  template <class Value>
  double dispersion(const Value& value) const;
  /// The node count of the first level measure_placement draws, for n vertices.
  static uint64_t first_placement_level(uint64_t n);
  /// Marks the input vertices that lie on an edge of one face alone, the outline, in on_outline_
  /// (Outline::kAuto, docs/FORMAT.md §5.8, §6.1.2); returns how many.
  size_t mark_outline_vertices();
  static constexpr uint64_t kFirstLevel = 2048, kSecondLevel = 8192;

  StreamHeader header_;
  std::vector<std::array<uint32_t, 3>> qpos_;  // quantized positions
  std::vector<Triangle> tris_;                 // input faces, degenerate and repeated ones removed
  std::vector<uint32_t> vt_offset_, vt_list_;  // vertex -> incident faces
  std::vector<uint32_t> perm_;                 // vertices, grouped by node
  std::vector<uint32_t> begin_;                // per node: first index into perm_
  std::vector<uint32_t> internal_of_;          // input vertex -> internal number (renumber_spatially)
  std::vector<NodeId> vnode_;                  // per vertex: its node
  std::vector<uint32_t> pq_;                   // per vertex: quantized property components
  std::vector<uint8_t> on_outline_;            // per vertex: on the outline (streams with outline points)
  size_t stride_ = 0;                          // property components per vertex
  uint64_t dropped_ = 0;

  Complex cx_;
  SplitModels models_;
  kdtree::DriveData drive_;
  std::vector<float> curvature_;  // from compute_curvature() until prepare_drive() takes it
  kdtree::SaliencySearch saliency_;
  double threshold_ = 0;
  static constexpr double kCentreGain = 1.5;
  properties::PropertyModels property_models_;
  kdtree::Traversal order_;
  SplitDecisions d_;
  ConnectivityScratch scratch_;
  std::vector<std::pair<uint64_t, uint32_t>> tri_keys_;  // sorted (x, y) -> index in the parent's tris
  std::array<double, 2> placement_error_{};           // Taubin, thin-plate (measure_placement): to the centroids
  std::array<double, 2> shading_error_{};             // the same levels' normals against the input's
  std::array<std::array<double, 2>, 2> means_error_{};  // per placement: cell, moved means
  uint64_t next_placement_check_ = UINT64_MAX;        // node count of the next measure
};

/// The stream of the events `kd` has coded into `enc` (all of them): the header, the bytes, the costs.
EncodeResult finish_stream(KdEncoder& kd, entropy::RangeEncoder& enc, uint64_t events);

/// EncoderOptions::choose_data_cuts (cut_choice.cpp): the stream of the candidate cut policy
/// whose levels at 2, 3 and 4 bpv lie nearest the driving values and the input's shape.
Expected<EncodeResult> encode_choosing_cuts(const Mesh& mesh, const StreamParams& params, const EncoderOptions& options);

/// EncoderOptions::verify: `bytes`, the stream `kd` has just finished, decodes completely to the
/// encoder's own reconstruction (image_mesh), or kInternal says what differs.
Status verify_stream(const std::vector<uint8_t>& bytes, const KdEncoder& kd);

}  // namespace salient::codec
