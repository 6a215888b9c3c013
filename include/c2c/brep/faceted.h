// The seed's first milestone, "directly importing triangles into a CAD system": a scan mesh
// becomes a shell of planar faces sharing exact edges, and a solid when the mesh is closed.
#pragma once

#include "c2c/brep/shape.h"
#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"

namespace c2c {

struct FacetedResult {
  Shape shape;
  std::size_t faces = 0;               // triangles that became faces
  std::size_t skipped_degenerate = 0;  // zero-area triangles that could not be faces
  bool solid = false;                  // the mesh was closed and oriented: shape is a solid
};

// Throws c2c::Error(kInput) when the cloud has no triangles.
FacetedResult build_faceted(const PointCloud& mesh, const ProgressFn& progress = {});

}  // namespace c2c
