// Which closed solid a scan supports: the policy around build_solid. The seen faces' solid first;
// where it fails or leaves seen points off its boundary, again with closing planes the scan did
// not see (the planes that bound the scan in the part's frame, where its faces end), kept when they
// explain more of the scan and cover a minor part of the solid's area. A single range image shows
// one side of the part: nothing behind it is inferred. A solid most of the faces' points are not on
// is the wrong model and is not kept.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "c2c/brep/solid.h"
#include "c2c/fit/surface.h"

namespace c2c {

struct ClosureOptions {
  // density required; time_limit_s (seconds) bounds every attempt together: past it the result
  // is no solid
  SolidOptions solid = {.time_limit_s = 12};
  bool one_view = false;  // the scan is a single range image: no closing planes ...
  // ... unless the part stands on this plane (a table; its normal out of the part): then it is
  // the part's bottom, and the first direction of the closing planes' frame, from any view. Its
  // face counts as seen where the inferred share of the area is judged, since points (the
  // support's) place it.
  std::optional<Plane> support;
  // The scan's random noise sigma: a closing plane lies where the points' blurred edge is, not
  // at the outermost point (0: there).
  double noise = 0;
  // A solid closed by faces the scan did not see is kept while those cover at most this much of
  // its area; beyond, the scan is too partial for a solid.
  double max_inferred_area = 0.45;
  // The kept solid has at least this fraction of the faces' points on its boundary ...
  double min_explained = 0.8;
  // ... or, from a single range image, this fraction: a solid its surfaces close by themselves
  // (a sphere, a torus) must explain nearly all of the one side seen, as nothing is inferred.
  double min_explained_one_view = 0.95;
  // A solid of the seen faces that explains less than this tries the closing planes too ...
  double well_explained = 0.95;
  // ... whose solid replaces it when it explains at least this much more (else the seen faces'
  // solid, which infers nothing, is the better-founded one).
  double min_gain = 0.02;
  // Seen faces reach the closing planes when they span the scan's box, which multiplies the
  // cells: only a face set of at most this size affords it.
  std::size_t max_faces_spanning_box = 20;
};

enum class ClosureOutcome {
  kClosed,       // a closed, valid solid explains the scan
  kNoSolid,      // no attempt gave a closed, valid solid (SolidResult::note says why)
  kTooPartial,   // a closed solid needs too much area the scan did not see
  kUnexplained,  // the best closed solid has too few of the points on its faces
};

struct Closure {
  ClosureOutcome outcome = ClosureOutcome::kNoSolid;
  // The solid (shape null, not closed nor valid, no mass, unless kClosed) and its note: why there
  // is none. Its faces' and edges' ids name the faces given, then `closing`.
  SolidResult solid;
  // The closing planes the solid was built with (empty: none); the support first, when given.
  std::vector<Plane> closing;
};

// `faces` as build_solid takes them; `scan` every point of the scan, whose extent in the part's
// frame places the closing planes.
Closure close_solid(std::vector<SolidFace> faces, std::span<const Eigen::Vector3d> scan,
                    const ClosureOptions& options);

// Fraction of a solid's area no point supports (1 for a solid without faces); faces on the
// SolidFace `seen_source` count as supported.
double inferred_area_fraction(const SolidResult& solid, int seen_source = -1);

}  // namespace c2c
