#include "c2c/fit/fit_result.h"

#include <cmath>

namespace c2c {

void evaluate(FitResult& r, std::span<const Eigen::Vector3d> points) {
  r.residuals.resize(points.size());
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = signed_distance(r.surface, points[i]);
    r.residuals[i] = d;
    sum += d * d;
    worst = std::max(worst, std::abs(d));
  }
  r.rms = points.empty() ? 0 : std::sqrt(sum / double(points.size()));
  r.max_error = worst;
}

FitResult make_result(const Surface& s, std::span<const Eigen::Vector3d> points) {
  FitResult r{s, {}, 0, 0, {}, 0};
  evaluate(r, points);
  return r;
}

}  // namespace c2c
