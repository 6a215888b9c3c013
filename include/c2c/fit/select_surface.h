// Model selection: fit every kind and keep the one with the lowest Bayesian information criterion
// computed with the noise level, so that a higher-order kind must explain the data significantly
// better to win; equal scores go to the lower order (plane < sphere < cylinder < cone < torus).
//   score_k = RSS_k / sigma^2 + p_k ln N,   sigma = the given noise, or else the smallest
//   RSS_k / (N - p_k) over the kinds (floored at 1e-9 of the points' extent)
// A plane explained to within the noise is never upgraded to a large-radius cylinder: the
// cylinder must lower RSS / sigma^2 by more than 2 ln N; and a kind whose surface stays within
// sigma of a simpler kind's (fewer curvatures that are not zero: plane, cylinder, cone, sphere,
// torus) over all the points cannot win at all (curvature the noise hides is none).
#pragma once

#include <optional>
#include <vector>

#include "c2c/fit/fit_primitives.h"

namespace c2c {

enum class FitMethod {
  kGeometric,  // type-specific initial estimates + geometric refinement (the default)
  kSeedSvd,    // the seed's reduced-basis SVD quadric (Pratt basis) + TLS plane, no refinement
  kSeedSvdSimple,  // the same with the simple basis
  kTaubin,     // Taubin's quadric + TLS plane, no refinement
};

struct SelectOptions {
  FitMethod method = FitMethod::kGeometric;
  std::vector<SurfaceKind> kinds = {SurfaceKind::kPlane, SurfaceKind::kSphere, SurfaceKind::kCylinder,
                                    SurfaceKind::kCone, SurfaceKind::kTorus};
  std::optional<double> noise;  // sigma of the points about the surface, when known (ScanStats)
  GeometricFitOptions geometric;
  // Kinds are compared on an evenly strided subset of at most this many points; the winner is
  // then refined on all of them.
  std::size_t selection_points = 1024;
  // Robust scores: residuals beyond this many sigmas count as this many sigmas, so that a few
  // points of a neighbouring face (a tangent fillet at a region's border) cannot make a curved
  // kind win over the plane that explains everything else. Unset: plain RSS.
  std::optional<double> truncate_sigmas;
};

struct Selection {
  FitResult best;                     // over all the points
  std::vector<FitResult> candidates;  // every kind that could be fitted (on the selection subset)
  std::vector<double> scores;         // one per candidate
};

std::optional<Selection> select_surface(const FitInput& in, const SelectOptions& options = {});

}  // namespace c2c
