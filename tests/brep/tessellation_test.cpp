// The display mesh: it covers the model (area), its triangles face out of the material (the
// divergence theorem gives the volume back), every face has triangles, and the edges drawn are
// the model's real edges (no seams).
#include "c2c/brep/tessellation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "c2c/synth/model_library.h"

namespace c2c {
namespace {

struct Sums {
  double area = 0, volume = 0;
};

Sums integrate(const ShapeMesh& m) {
  Sums s;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    s.area += 0.5 * cross.norm();
    s.volume += a.dot(b.cross(c)) / 6;  // signed tetrahedron volume: positive when facing out
  }
  return s;
}

TEST(Tessellation, CoversTheModelWithOutwardTriangles) {
  for (const char* name : {"block", "counterbore", "sphere", "elbow", "doorknob", "torus_ring"}) {
    SCOPED_TRACE(name);
    const Shape shape = synth::build_model(name);
    const ShapeSummary summary = shape.summary();
    const ShapeMesh m = tessellate(shape, 0.02);
    ASSERT_EQ(m.faces, summary.faces);
    ASSERT_EQ(m.triangle_face.size(), m.triangles.size());
    std::vector<int> per_face(m.faces, 0);
    for (int f : m.triangle_face) ++per_face[f];
    for (int f = 0; f < m.faces; ++f) EXPECT_GT(per_face[f], 0) << "face " << f;
    const Sums s = integrate(m);
    // Chords of sagitta 0.02 on the smallest radius here (6 mm, the counterbore's hole) lose
    // 4 x 0.02 / (3 x 6) = 0.4% of a circle's area, less of its perimeter: 1% bounds both.
    EXPECT_NEAR(s.area, summary.area, 0.01 * summary.area);
    EXPECT_NEAR(s.volume, summary.volume, 0.01 * summary.volume);
    // Vertex normals agree with the triangles' winding.
    int agree = 0;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d n =
          (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
      agree += n.dot(m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]) > 0;
    }
    // The normals are the surface's at each vertex, so every triangle should agree; the 2% spare
    // is for slivers at poles and seams, not a measured rate.
    EXPECT_GT(agree, 0.98 * m.triangles.size());
    if (summary.faces > 1) {
      EXPECT_FALSE(m.edges.empty()) << "faces meet along edges";
    }
    for (const MeshEdge& e : m.edges) {
      EXPECT_GE(e.points.size(), 2u);
      EXPECT_GE(e.face_b, 0) << "a closed solid has no free edge";
      EXPECT_NE(e.face_a, e.face_b);
    }
  }
}

TEST(Tessellation, EdgesAreTheModelsRealEdges) {
  // A block: 12 straight edges, each of its own length. A sphere: only its seam and poles,
  // which are not drawn.
  const ShapeMesh block = tessellate(synth::build_model("block"));
  ASSERT_EQ(block.edges.size(), 12u);
  double length = 0;
  for (const MeshEdge& e : block.edges) length += (e.points.back() - e.points.front()).norm();
  // Straight edges: each polyline's ends are the block's corners, exact up to rounding.
  EXPECT_NEAR(length, 4 * (60 + 40 + 20), 1e-6);
  EXPECT_TRUE(tessellate(synth::build_model("sphere")).edges.empty());
}

TEST(Tessellation, NullShapeGivesAnEmptyMesh) {
  const ShapeMesh m = tessellate(Shape());
  EXPECT_TRUE(m.triangles.empty());
  EXPECT_EQ(m.faces, 0);
}

}  // namespace
}  // namespace c2c
