// The encoder's kd-tree walk (encoder only): partitions the quantized vertices cell by cell,
// derives the true connectivity of every split from the input triangles, and codes it through
// the shared event coder. Also gives the encoder's own reconstruction after any number of
// events, computed from the input alone, which the tests compare with the decoder's output.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "codec/complex.h"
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
  uint64_t run(entropy::RangeEncoder& enc, uint64_t max_events, bool progress);

  const StreamHeader& header() const { return header_; }
  uint64_t dropped_triangles() const { return dropped_; }
  const Complex& complex() const { return cx_; }
  /// Per input vertex: the node (cell) holding it after the events run so far.
  const std::vector<NodeId>& vertex_nodes() const { return vnode_; }

  /// The image of the input under the current cells: one vertex per node (cell centre), each
  /// input triangle whose corners lie in three cells once per orientation. Independent of the
  /// connectivity coder.
  Mesh image_mesh() const;

 private:
  /// Codes the connectivity and properties of a split of `c` by `cut` (axis -1: virtual).
  void split_connectivity(entropy::RangeEncoder& enc, NodeId c, const kdtree::Cut& cut, uint32_t n1, uint8_t history);
  /// The data-driven choice for a cell: axis symbol (3 = middle) and plane index.
  std::pair<int, int> choose_plane(NodeId c);
  Status prepare_drive(const EncoderOptions& options);
  /// The curvature drive's metric per vertex, into curvature_ (encoder only, never stored).
  Status compute_curvature(const Mesh& mesh);
  void derive_truth(NodeId c, NodeId c2, uint32_t begin, uint32_t end);

  StreamHeader header_;
  std::vector<std::array<uint32_t, 3>> qpos_;  // quantized positions
  std::vector<Triangle> tris_;                 // input faces, degenerate and repeated ones removed
  std::vector<uint32_t> vt_offset_, vt_list_;  // vertex -> incident faces
  std::vector<uint32_t> perm_;                 // vertices, grouped by node
  std::vector<uint32_t> begin_;                // per node: first index into perm_
  std::vector<NodeId> vnode_;                  // per vertex: its node
  std::vector<uint32_t> pq_;                   // per vertex: quantized property components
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
  std::unordered_map<uint64_t, uint32_t> tri_index_;  // (x, y) -> index in the parent's tris
};

/// EncoderOptions::verify: `bytes`, the stream `kd` has just finished, decodes completely to the
/// encoder's own reconstruction (image_mesh), or kInternal says what differs.
Status verify_stream(const std::vector<uint8_t>& bytes, const KdEncoder& kd);

}  // namespace salient::codec
