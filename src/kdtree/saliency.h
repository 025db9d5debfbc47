// The data-driven cut's choice (paper §3.1), encoder only: voxelise the cell, average the
// driving properties per voxel, score every candidate plane by equation 1 over mirror voxel
// pairs, keep the best.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "kdtree/cell.h"

namespace salient::kdtree {

/// The driving data of every vertex: `terms` points of 3 coordinates each in a space where
/// Euclidean distance is the property's distance (PropertyType::metric), and their weights.
struct DriveData {
  const std::vector<std::array<uint32_t, 3>>* positions = nullptr;  // quantized
  std::vector<float> metric;    // per vertex: terms x 3
  std::vector<double> weights;  // per term
  int terms() const { return static_cast<int>(weights.size()); }
};

struct PlaneChoice {
  int axis = -1;  // -1: no candidate had a pair of non-empty mirror voxels
  int index = 0;  // 1..voxels-1 on that axis
  double saliency = 0;
  std::array<int, 3> centre_index{};        // per axis: the plane nearest the cell's centre
  std::array<double, 3> centre_saliency{};  // and its saliency
};

class SaliencySearch {
 public:
  /// The most salient plane of `box` for the vertices `verts[0..count)`, with `voxels` per
  /// axis. Mirror pairs reach up to two slabs on each side of a plane.
  PlaneChoice most_salient_plane(const Box& box, const std::array<int, 3>& voxels, const uint32_t* verts,
                                 uint32_t count, const DriveData& drive);

 private:
  std::vector<uint32_t> counts_;
  std::vector<double> sums_;   // per voxel: terms x 3
  std::vector<double> means_;  // likewise, averaged
  std::vector<double> term_sum_;
};

}  // namespace salient::kdtree
