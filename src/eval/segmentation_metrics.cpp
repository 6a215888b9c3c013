#include "c2c/eval/segmentation_metrics.h"

#include <algorithm>
#include <cmath>

#include "c2c/core/error.h"
#include "c2c/eval/assignment.h"
#include "c2c/eval/param_error.h"

namespace c2c::eval {

namespace {

int kind_slot(const Labelled& l, int label) {
  const auto it = l.surfaces.find(label);
  if (it != l.surfaces.end() && it->second) return static_cast<int>(kind_of(*it->second));
  return l.free_form.count(label) ? static_cast<int>(SurfaceKind::kBSpline) : kKindSlots - 1;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

SegmentationMetrics evaluate_segmentation(const Labelled& truth, const Labelled& predicted,
                                          double diagonal, const EvalOptions& options) {
  if (truth.labels.size() != predicted.labels.size())
    throw Error(ErrorCode::kInput, "evaluation: " + std::to_string(truth.labels.size()) +
                                       " ground-truth labels but " +
                                       std::to_string(predicted.labels.size()) + " predicted");
  SegmentationMetrics m;
  const std::size_t n = truth.labels.size();
  std::map<int, long> truth_size, pred_size;
  std::map<std::pair<int, int>, long> overlap;
  long inliers = 0, covered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int t = truth.labels[i], p = predicted.labels[i];
    if (t >= 0) {
      ++inliers;
      ++truth_size[t];
      if (p >= 0) ++covered;
    }
    if (p >= 0) ++pred_size[p];
    if (t >= 0 && p >= 0) ++overlap[{t, p}];
  }
  const double min_points = options.significant * static_cast<double>(n);
  std::vector<int> groups, segments;
  for (const auto& [g, c] : truth_size)
    if (c >= min_points) groups.push_back(g);
  for (const auto& [s, c] : pred_size)
    if (c >= min_points) segments.push_back(s);
  m.groups = static_cast<int>(groups.size());
  m.segments = static_cast<int>(segments.size());
  m.coverage = inliers ? double(covered) / double(inliers) : 0;
  m.segments_per_group = groups.empty() ? 0 : double(segments.size()) / double(groups.size());
  if (groups.empty()) return m;

  Eigen::MatrixXd iou = Eigen::MatrixXd::Zero(groups.size(), segments.size());
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = 0; b < segments.size(); ++b) {
      const auto it = overlap.find({groups[a], segments[b]});
      if (it == overlap.end()) continue;
      const double inter = double(it->second);
      iou(a, b) = inter / (double(truth_size[groups[a]]) + double(pred_size[segments[b]]) - inter);
    }
  const std::vector<int> match = min_cost_assignment(-iou);
  double sum = 0, weighted = 0, weight = 0;
  int same_type = 0;
  std::vector<double> radius, axis, position;
  for (std::size_t a = 0; a < groups.size(); ++a) {
    const double size = double(truth_size[groups[a]]);
    const double value = match[a] >= 0 ? iou(a, match[a]) : 0.0;
    sum += value;
    weighted += value * size;
    weight += size;
    if (match[a] < 0 || value <= 0) continue;
    ++m.matched;
    const int seg = segments[match[a]];
    const int tk = kind_slot(truth, groups[a]), pk = kind_slot(predicted, seg);
    ++m.confusion[tk][pk];
    if (tk != pk) continue;
    ++same_type;
    const auto& ts = truth.surfaces.at(groups[a]);
    const auto& ps = predicted.surfaces.at(seg);
    if (ts && ps) {
      const ParamError e = compare_surfaces(*ps, *ts, diagonal);
      const bool free_form = tk == static_cast<int>(SurfaceKind::kBSpline);  // position only
      if (tk != static_cast<int>(SurfaceKind::kPlane) &&
          tk != static_cast<int>(SurfaceKind::kCone) && !free_form)
        radius.push_back(e.radius);
      if (tk != static_cast<int>(SurfaceKind::kSphere) && !free_form) axis.push_back(e.angle);
      position.push_back(e.position);
    }
  }
  m.mean_iou = sum / double(groups.size());
  m.weighted_iou = weight > 0 ? weighted / weight : 0;
  m.type_accuracy = m.matched ? double(same_type) / double(m.matched) : 0;
  m.radius_error = median(radius);
  m.axis_error = median(axis);
  m.position_error = median(position);
  return m;
}

}  // namespace c2c::eval
