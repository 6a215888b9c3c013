// Internal to snap: the relation detectors. Each looks at the input fits (Problem::start()) and
// adds the near-relations it finds with the constraint that makes each exact. The order is the
// priority: when a face's residual outgrows its bound, the last relation found on it goes first.
#pragma once
#include <utility>
#include <vector>

#include "c2c/snap/snap.h"
#include "problem.h"

namespace c2c::snap_detail {

struct Tolerances {
  double sin_angle = 0;  // sine of the angle under which directions are parallel (or normal)
  double distance = 0;   // offsets, axis distances and radii closer than this are equal
};

struct Detected {
  std::vector<Relation> relations;
  std::vector<Constraint> constraints;  // constraints[k] makes relations[k] exact
};

// `points[i]` is face i's point count (the larger face leads its class); tangency is sought only
// between the `adjacent` faces.
Detected detect_relations(const Problem& problem, const std::vector<std::size_t>& points,
                          const std::vector<std::pair<int, int>>& adjacent, const Tolerances& tol);

}  // namespace c2c::snap_detail
