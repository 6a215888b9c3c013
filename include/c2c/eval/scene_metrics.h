// Scene quality against ground truth (issue 19's measures): objects matched one to one by the
// Hungarian method on IoU; their mean IoU, how many are found, and the support's IoU.
#pragma once

#include <cstddef>
#include <span>

namespace c2c::eval {

// Per point: an object id (0, 1, ...), -1 the support, below -1 neither (missing, clutter).
struct SceneMetrics {
  int objects = 0;         // truth objects of at least min_points points
  int found = 0;           // of them, matched to an object with IoU 0.5 or more
  double mean_iou = 0;     // over them, 0 for an unmatched one
  double support_iou = 0;  // of the points labelled -1
};

// Throws c2c::Error(kInput) when the label arrays differ in length.
SceneMetrics evaluate_scene(std::span<const int> truth, std::span<const int> found,
                            std::size_t min_points);

}  // namespace c2c::eval
