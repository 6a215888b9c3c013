#include "c2c/eval/scene_metrics.h"

#include <Eigen/Core>
#include <algorithm>
#include <map>
#include <vector>

#include "c2c/core/error.h"
#include "c2c/eval/assignment.h"

namespace c2c::eval {

SceneMetrics evaluate_scene(std::span<const int> truth, std::span<const int> found,
                            std::size_t min_points) {
  if (truth.size() != found.size())
    throw Error(ErrorCode::kInput, "evaluate_scene: " + std::to_string(truth.size()) +
                                       " truth labels against " + std::to_string(found.size()));
  std::map<int, std::size_t> truth_size, found_size;
  std::map<std::pair<int, int>, std::size_t> both;
  std::size_t support_t = 0, support_f = 0, support_both = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] >= 0) ++truth_size[truth[i]];
    if (found[i] >= 0) ++found_size[found[i]];
    if (truth[i] >= 0 && found[i] >= 0) ++both[{truth[i], found[i]}];
    support_t += truth[i] == -1;
    support_f += found[i] == -1;
    support_both += truth[i] == -1 && found[i] == -1;
  }
  SceneMetrics m;
  const std::size_t support_union = support_t + support_f - support_both;
  m.support_iou = support_union > 0 ? double(support_both) / double(support_union) : 0;
  std::vector<int> rows, cols;
  for (const auto& [o, n] : truth_size)
    if (n >= min_points) rows.push_back(o);
  for (const auto& [o, n] : found_size) cols.push_back(o);
  m.objects = static_cast<int>(rows.size());
  if (rows.empty() || cols.empty()) return m;
  Eigen::MatrixXd iou = Eigen::MatrixXd::Zero(rows.size(), cols.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const auto it = both.find({rows[r], cols[c]});
      if (it == both.end()) continue;
      const double inter = double(it->second);
      iou(r, c) = inter / (double(truth_size[rows[r]] + found_size[cols[c]]) - inter);
    }
  const std::vector<int> match = min_cost_assignment(-iou);
  double sum = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double v = match[r] >= 0 ? iou(r, match[r]) : 0;
    sum += v;
    m.found += v >= 0.5;
  }
  m.mean_iou = sum / double(rows.size());
  return m;
}

}  // namespace c2c::eval
