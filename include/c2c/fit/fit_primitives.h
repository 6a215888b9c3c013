// Type-specific fits: a closed-form or normal-based initial estimate (plane by total least squares;
// sphere algebraically; cylinder axis from the normals' covariance; cone axis and apex from the
// normals; torus axis as the line meeting every normal line), refined by geometric least squares.
// Without normals, cylinders and cones start from the Taubin quadric instead, and tori are not
// attempted.
#pragma once

#include <optional>
#include <span>
#include <vector>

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

// `extra_starts` are further initial estimates of the same kind (see nested_starts); the best
// refined start wins.
std::optional<FitResult> fit_sphere(const FitInput& in, const GeometricFitOptions& options = {});
std::optional<FitResult> fit_cylinder(const FitInput& in, const GeometricFitOptions& options = {});
std::optional<FitResult> fit_cone(const FitInput& in, const GeometricFitOptions& options = {},
                                  const std::vector<Surface>& extra_starts = {});
std::optional<FitResult> fit_torus(const FitInput& in, const GeometricFitOptions& options = {},
                                   const std::vector<Surface>& extra_starts = {});

std::optional<FitResult> fit_kind(SurfaceKind kind, const FitInput& in,
                                  const GeometricFitOptions& options = {},
                                  const std::vector<Surface>& extra_starts = {});

// Initial estimates of `target` (cone or torus) that start as the given cylinder: a cone of 2
// degrees opening either way along its axis, tori with a major radius of 20 cylinder radii
// bending toward each of four sides. On small patches (a 30-degree arc) the normals are too
// noisy to place a cone's apex or a torus' axis, but the cylinder is always found, and the
// geometric refinement bends it into the better kind when the data says so.
std::vector<Surface> nested_starts(const Cylinder& c, SurfaceKind target,
                                   std::span<const Eigen::Vector3d> points);

}  // namespace c2c
