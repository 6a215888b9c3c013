// What a fit returns: the surface, per-point signed residuals, rms / max error, and a standard
// error for each CAD parameter (from the covariance of the geometric least-squares problem).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c {

struct FitResult {
  Surface surface;
  std::vector<double> residuals;  // signed orthogonal distance of each point
  double rms = 0;
  double max_error = 0;
  // Named standard errors: positions in the input's units, directions and angles in radians.
  std::vector<std::pair<std::string, double>> std_errors;
  int iterations = 0;  // of the geometric refinement (0 for closed-form and algebraic fits)
};

// Fills residuals, rms and max_error of r for `points`.
void evaluate(FitResult& r, std::span<const Eigen::Vector3d> points);

// A FitResult with residuals and errors filled, and no standard errors.
FitResult make_result(const Surface& s, std::span<const Eigen::Vector3d> points);

}  // namespace c2c
