// Where the scan supports no closed solid: each segmented face as a surface patch bounded by its
// points' outline: planes by the convex hull of the points on the plane, curved kinds by the
// range of the points' surface parameters (angles wrapped at the largest gap). The patch edges
// follow the scan, so they are approximate, not surface intersections.
#pragma once

#include <vector>

#include "c2c/brep/shape.h"
#include "c2c/fit/surface.h"

namespace c2c {

struct PatchResult {
  Shape shape;                // a compound of faces, in the order given (null faces skipped)
  std::vector<double> areas;  // per input face; 0 when no patch could be made
};

// faces[i] is the surface and points[i] its points.
PatchResult build_patches(const std::vector<Surface>& surfaces,
                          const std::vector<std::vector<Eigen::Vector3d>>& points);

}  // namespace c2c
