// Segmentation quality against ground truth: predicted segments are matched one-to-one to
// ground-truth surface groups by the Hungarian method on IoU; then mean IoU (over groups holding
// at least 0.5% of the points, and point-weighted), type accuracy over matched pairs with its
// confusion matrix, coverage, segments per group, and parameter errors of matched same-kind pairs.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c::eval {

struct Labelled {
  std::vector<int> labels;                         // one per point; -1: unassigned / outlier
  std::map<int, std::optional<Surface>> surfaces;  // per label; nullopt: unknown kind
  // Labels whose nullopt surface is a free-form face of known kind (ground truth typed bspline
  // without params) rather than an unknown one.
  std::set<int> free_form;
};

// Kinds in the confusion matrix: the six surface kinds (bspline the last), then "unknown".
constexpr int kKindSlots = 7;

struct SegmentationMetrics {
  double mean_iou = 0;
  double weighted_iou = 0;
  double type_accuracy = 0;
  double coverage = 0;            // labelled fraction of the ground truth's non-outlier points
  double segments_per_group = 0;  // significant segments / significant groups
  int groups = 0;                 // significant ground-truth groups
  int segments = 0;               // significant predicted segments
  int matched = 0;
  std::array<std::array<int, kKindSlots>, kKindSlots> confusion{};  // [truth kind][predicted kind]
  // Medians over matched same-kind pairs: relative radius error, axis angle (radians), position
  // error as a fraction of the diagonal.
  double radius_error = 0;
  double axis_error = 0;
  double position_error = 0;
};

struct EvalOptions {
  double significant = 0.005;  // a group or segment counts from this fraction of the points
};

// Throws c2c::Error(kInput) when the label arrays differ in length.
SegmentationMetrics evaluate_segmentation(const Labelled& truth, const Labelled& predicted,
                                          double diagonal, const EvalOptions& options = {});

}  // namespace c2c::eval
