// Model selection: fit every kind and keep the one with the lowest Bayesian information criterion
// computed with the noise level, so that a higher-order kind must explain the data significantly
// better to win; equal scores go to the lower order (plane < sphere < cylinder < cone < torus).
//   score_k = RSS_k / sigma^2 + p_k ln N,   sigma = the given noise, or else the smallest
//   RSS_k / (N - p_k) over the kinds (floored at 1e-9 of the points' extent)
// A plane explained to within the noise is never upgraded to a large-radius cylinder: the
// cylinder must lower RSS / sigma^2 by more than 2 ln N; and a kind whose surface stays within
// sigma of a simpler kind's (fewer curvatures that are not zero: plane, cylinder, cone, sphere,
// torus) over all the points cannot win at all (curvature the noise hides is none).
// Nor can a degenerate surface, one a designer would not draw for points of this extent (see
// degenerate_for): it is the simpler kind bent by the scan's systematic error (calibration warp,
// disparity terraces), which a score against the random noise alone would pay curvature for.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "c2c/fit/fit_primitives.h"

namespace c2c {

enum class FitMethod {
  kGeometric,      // type-specific initial estimates + geometric refinement (the default)
  kSeedSvd,        // the seed's reduced-basis SVD quadric (Pratt basis) + TLS plane, no refinement
  kSeedSvdSimple,  // the same with the simple basis
  kTaubin,         // Taubin's quadric + TLS plane, no refinement
};

struct SelectOptions {
  FitMethod method = FitMethod::kGeometric;
  std::vector<SurfaceKind> kinds = {SurfaceKind::kPlane, SurfaceKind::kSphere,
                                    SurfaceKind::kCylinder, SurfaceKind::kCone,
                                    SurfaceKind::kTorus};
  std::optional<double> noise;  // sigma of the points about the surface, when known (ScanStats)
  GeometricFitOptions geometric;
  // Kinds are compared on an evenly strided subset of at most this many points; the winner is
  // then refined on all of them.
  std::size_t selection_points = 1024;
  // Robust scores: residuals beyond this many sigmas count as this many sigmas, so that a few
  // points of a neighbouring face (a tangent fillet at a region's border) cannot make a curved
  // kind win over the plane that explains everything else. Unset: plain RSS.
  std::optional<double> truncate_sigmas;
  // Degenerate candidates (degenerate_for) may not win. Off for a small seed patch, whose extent
  // says little about the face it will grow into.
  bool reject_degenerate = true;
  // The extent degenerate kinds are judged against: of the face the points are a core of; unset,
  // the points' own (the diagonal of their bounding box).
  std::optional<double> extent;
};

struct Selection {
  FitResult best;                     // over all the points
  std::vector<FitResult> candidates;  // every kind that could be fitted (on the selection subset)
  std::vector<double> scores;         // one per candidate
  // Per candidate: why it could not win (empty: it could): a simpler kind in disguise, or
  // degenerate.
  std::vector<std::string> vetoes;
};

// Why `s` is a surface no designer would draw for points spanning `extent` (the diagonal of their
// bounding box), or nullopt: a sphere or cylinder of radius over ten times the extent (a plane
// bent by a few sigmas), a cone within 1 degree of a cylinder or 10 degrees of a plane, a torus
// whose tube is wider than its major radius (a self-intersecting spindle) or whose tube or major
// radius is over ten times the extent (a cylinder bent by a few sigmas). select_surface keeps its
// winner's refinement on all the points only when that is not degenerate either.
std::optional<std::string> degenerate_for(const Surface& s, double extent);

std::optional<Selection> select_surface(const FitInput& in, const SelectOptions& options = {});

}  // namespace c2c
