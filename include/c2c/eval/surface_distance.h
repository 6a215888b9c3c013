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

// With normals, the distance to the nearest sample's tangent plane: free of the sampling's own
// spacing, which otherwise dominates the figure for surfaces that agree.
SurfaceDistance two_sided_distance(const std::vector<Eigen::Vector3d>& a,
                                   const std::vector<Eigen::Vector3d>& b, double diagonal,
                                   const std::vector<Eigen::Vector3d>& a_normals = {},
                                   const std::vector<Eigen::Vector3d>& b_normals = {});

}  // namespace c2c::eval
