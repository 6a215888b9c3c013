// Type-specific fits: a closed-form or normal-based initial estimate (plane by total least squares;
// sphere algebraically; cylinder axis from the normals' covariance; cone axis and apex from the
// normals; torus axis as the line meeting every normal line), refined by geometric least squares.
// Without normals, cylinders and cones start from the Taubin quadric instead, and tori are not
// attempted.
#pragma once

#include <optional>
#include <span>

#include "c2c/fit/fit_result.h"
#include "c2c/fit/geometric_fit.h"

namespace c2c {

struct FitInput {
  std::span<const Eigen::Vector3d> points;
  std::span<const Eigen::Vector3d> normals;  // empty, or one per point (orientation not needed)
};

// Total least squares: centroid and the covariance's smallest eigenvector. Exact for points on a
// plane in any position, including every point having x = 0 (the seed's degenerate case).
std::optional<FitResult> fit_plane(std::span<const Eigen::Vector3d> points);

std::optional<FitResult> fit_sphere(const FitInput& in, const GeometricFitOptions& options = {});
std::optional<FitResult> fit_cylinder(const FitInput& in, const GeometricFitOptions& options = {});
std::optional<FitResult> fit_cone(const FitInput& in, const GeometricFitOptions& options = {});
std::optional<FitResult> fit_torus(const FitInput& in, const GeometricFitOptions& options = {});

std::optional<FitResult> fit_kind(SurfaceKind kind, const FitInput& in,
                                  const GeometricFitOptions& options = {});

}  // namespace c2c
