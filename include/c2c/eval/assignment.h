// Minimum-cost assignment (the Hungarian method, Kuhn-Munkres with potentials, O(n^2 m)) for
// rectangular cost matrices: used to match predicted segments to ground-truth surface groups.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace c2c::eval {

// For each row, the column it is assigned to, or -1 (when there are more rows than columns).
// Every column gets at most one row; the total cost is minimal.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

}  // namespace c2c::eval
