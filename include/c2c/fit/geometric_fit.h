// Orthogonal-distance (geometric) least squares for every surface kind, by Levenberg-Marquardt in a
// well-conditioned local parametrisation re-centred at each step (directions move in their
// tangent plane, positions along the directions that change the distance), with analytic
// Jacobians; after Lukacs, Marshall & Martin, "Faithful least-squares fitting of spheres,
// cylinders, cones and tori for reliable segmentation" (ECCV 1998).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "c2c/fit/fit_result.h"

namespace c2c {

struct GeometricFitOptions {
  int max_iterations = 200;
  // Robust loss: Huber with this scale (in the input's units); plain least squares when unset.
  std::optional<double> huber_scale;
};

// Refines `initial`; nullopt when the problem degenerates (a radius or angle leaves its range, a
// cone's apex runs away to infinity: the data is not that kind).
std::optional<FitResult> refine_geometric(const Surface& initial,
                                          std::span<const Eigen::Vector3d> points,
                                          const GeometricFitOptions& options = {});

// d(residual_i) / d(local parameters) at s: N x parameter_count(kind). Its column space is the
// tangent space of the residual map, whatever the chart. Analytic kinds only (throws
// Error(kInternal) for a B-spline).
Eigen::MatrixXd residual_jacobian(const Surface& s, std::span<const Eigen::Vector3d> points);

// Standard errors of the CAD parameters at a least-squares solution: sigma^2 (J^T J)^-1 with
// sigma^2 = RSS / (N - p). Empty when the problem is singular.
std::vector<std::pair<std::string, double>> standard_errors(
    const FitResult& r, std::span<const Eigen::Vector3d> points);

}  // namespace c2c
