// A display mesh of a Shape: triangles tagged with the face they come from (TopExp face order,
// as in WriteShapeOptions::face_names) and every edge as a polyline with its adjacent faces.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "c2c/brep/shape.h"

namespace c2c {

struct MeshEdge {
  int face_a = -1, face_b = -1;         // faces the edge bounds; face_b -1: a free (open) boundary
  std::vector<Eigen::Vector3d> points;  // the polyline, in order
};

struct ShapeMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;       // per vertex, out of the material
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
  std::vector<int> triangle_face;             // face index of each triangle
  std::vector<MeshEdge> edges;                // seams and degenerated edges left out
  int faces = 0;
};

// Meshes `shape` with chordal tolerance `deflection` (0: 0.1% of the bounding-box diagonal).
// Leaves the shape as it was (the triangulation is removed again).
ShapeMesh tessellate(const Shape& shape, double deflection = 0);

}  // namespace c2c
