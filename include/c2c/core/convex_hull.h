// Convex hulls in the plane (Andrew's monotone chain), and the test of a point against one: the
// outline of a patch's points, the footprint of what stands on a support.
#pragma once
#include <Eigen/Core>
#include <vector>

namespace c2c {

// The hull's corners counter-clockwise, collinear points left out (fewer than three corners for
// fewer than three points or collinear ones).
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

// Whether q lies inside the counter-clockwise hull by more than `margin` from every side.
bool inside_hull(const std::vector<Eigen::Vector2d>& hull, const Eigen::Vector2d& q,
                 double margin = 0);

}  // namespace c2c
