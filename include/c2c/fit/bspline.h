// B-spline faces (the BSpline of surface.h): evaluation, the foot point of a point, and the fit of
// a face's scattered points. The fit is a height field over the points' principal plane: least
// squares on the heights' poles with a small penalty on their second differences (which only
// decides poles the points do not reach, extending the surface smoothly past them so that
// neighbouring faces can intersect it), the knots refined uniformly while the orthogonal residual
// stays above the noise and the points can carry more poles. The heights are re-weighted once per
// refinement so that the vertical residual stands for the orthogonal one on slopes.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "c2c/fit/fit_result.h"
#include "c2c/fit/surface.h"

namespace c2c {

// The surface point and its partial derivatives at (u, v), clamped into the domain.
struct BSplineJet {
  Eigen::Vector3d point, du, dv, duu, duv, dvv;
};
BSplineJet evaluate(const BSpline& s, double u, double v);

// Unit normal at (u, v), on the side of u_axis x v_axis.
Eigen::Vector3d normal_at(const BSpline& s, double u, double v);

// The parameters of the point of s nearest p: Newton on the squared distance from p's foot on
// the base plane, kept within the domain.
Eigen::Vector2d foot_parameters(const BSpline& s, const Eigen::Vector3d& p);

// The knots' Greville abscissae: where each pole sits along its parameter.
BSpline::Knots greville(const BSpline::Knots& knots);

// A clamped knot vector of `spans` equal spans over [lo, hi].
BSpline::Knots uniform_knots(double lo, double hi, int spans);

// The pole (i, j) in space.
Eigen::Vector3d pole(const BSpline& s, int i, int j);

struct BSplineFitOptions {
  double noise = 0;  // sigma of the points about the surface; refinement stops at 1.05 sigma
  std::size_t max_points = 5000;  // fitted on an even subsample of at most this many points
  int max_spans = 16;             // knot spans along the longer side of the domain
  double margin = 0.1;            // the domain reaches this share of the points' extent past them
  // A fit whose slope over the base plane exceeds this at a point is refused: no height field
  // over that plane describes the points.
  double max_slope = 3;
};

// nullopt for fewer than 50 points, points without a principal plane (collinear), or a fit
// steeper than max_slope. Residuals are orthogonal distances, on all the points; the caller
// judges them (points that are no height field at all, a closed tube, leave a residual far above
// the noise).
std::optional<FitResult> fit_bspline(std::span<const Eigen::Vector3d> points,
                                     const BSplineFitOptions& options);

}  // namespace c2c
