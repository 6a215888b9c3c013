// What each face of a B-rep is: its analytic surface in cloud2cad's terms (plane, sphere,
// cylinder, cone, torus) when it has one, its area, and which faces share one geometric surface
// (two halves of a bore), so ground truth and model search can speak of surfaces, not faces.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "c2c/brep/shape.h"
#include "c2c/fit/surface.h"

namespace c2c {

struct FaceInfo {
  int id = 0;                      // index in TopExp::MapShapes order (stable for a given shape)
  std::optional<Surface> surface;  // none for B-spline and other free-form faces
  double area = 0;
  int group = 0;  // faces with the same group lie on one geometric surface
};

// `tolerance` (in the model's units) decides when two faces lie on the same surface.
std::vector<FaceInfo> analyze_faces(const Shape& shape, double tolerance = 1e-6);

// Pairs (a < b) of faces (FaceInfo ids) that share an edge; a seam (one face on both sides)
// gives none.
std::vector<std::pair<int, int>> face_adjacency(const Shape& shape);

}  // namespace c2c
