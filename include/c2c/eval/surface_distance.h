// Two-sided distance between two sampled surfaces (a reconstruction and its original): for each
// sample of either, the distance to the nearest sample of the other; mean, 95th percentile and
// maximum, as fractions of a diagonal. Samples should be dense compared with the errors sought.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace c2c::eval {

struct SurfaceDistance {
  double mean = 0;
  double p95 = 0;
  double max = 0;
};

SurfaceDistance two_sided_distance(const std::vector<Eigen::Vector3d>& a,
                                   const std::vector<Eigen::Vector3d>& b, double diagonal);

}  // namespace c2c::eval
