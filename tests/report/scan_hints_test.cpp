// Where more scanning would help: a dent no face follows, a blob no surface explains, a face far
// sparser than the rest and a face no point saw are each found, where they are; plain noise
// raises nothing.
#include "c2c/report/scan_hints.h"

#include <gtest/gtest.h>

#include <random>

namespace c2c::report {
namespace {

struct Scene {
  std::vector<Eigen::Vector3d> positions;
  std::vector<int> labels;
  std::vector<double> residuals;
  ConversionReport report;
  ShapeMesh mesh;
  std::vector<int> model_faces;
};

// A 100 x 100 plate (face 0) sampled every 1 with noise 0.05, and a second square face of
// 40 x 40 (face 1, at x = 200) sampled every 1 too; both meshed as two triangles.
Scene plates() {
  Scene s;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.05);
  auto plate = [&](double x0, double size, int face) {
    for (int i = 0; i < size; ++i)
      for (int j = 0; j < size; ++j) {
        const double r = noise(rng);
        s.positions.push_back({x0 + i + 0.5, j + 0.5, r});
        s.labels.push_back(face);
        s.residuals.push_back(r);
      }
    const int v = static_cast<int>(s.mesh.vertices.size());
    for (const auto& [x, y] : {std::pair{0.0, 0.0}, {size, 0.0}, {size, size}, {0.0, size}}) {
      s.mesh.vertices.push_back({x0 + x, y, 0});
      s.mesh.normals.push_back({0, 0, 1});
    }
    s.mesh.triangles.push_back({v, v + 1, v + 2});
    s.mesh.triangles.push_back({v, v + 2, v + 3});
    s.mesh.triangle_face.insert(s.mesh.triangle_face.end(), 2, s.mesh.faces);
    s.model_faces.push_back(face);
    ++s.mesh.faces;
    ReportFace f;
    f.surface = Plane{{x0, 0, 0}, {0, 0, 1}};
    f.points = static_cast<std::size_t>(size * size);
    f.rms = 0.05;
    f.area = size * size;
    s.report.faces.push_back(f);
  };
  plate(0, 100, 0);
  plate(200, 40, 1);
  s.report.noise = 0.05;
  return s;
}

std::vector<ScanHint> hints(const Scene& s) {
  return scan_hints(s.positions, s.labels, s.residuals, s.report, s.mesh, s.model_faces);
}

TEST(ScanHints, PlainNoiseRaisesNothing) { EXPECT_TRUE(hints(plates()).empty()); }

TEST(ScanHints, FindsADentTheFaceDoesNotFollow) {
  Scene s = plates();
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    const Eigen::Vector3d& p = s.positions[i];
    if (s.labels[i] == 0 && (p.head<2>() - Eigen::Vector2d(30, 70)).norm() < 6) {
      s.positions[i].z() -= 1.0;  // a dent 1 deep, 12 across
      s.residuals[i] -= 1.0;
    }
  }
  const auto h = hints(s);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].kind, "high_residual");
  EXPECT_EQ(h[0].face, 0);
  // The dent holds 112 grid points (pi 36 = 113), symmetric about (30, 70), their 90th-percentile
  // distance 5.7; the margins are for the few 3-sigma noise points flagged beside them.
  EXPECT_NEAR(h[0].center.x(), 30, 1.0);
  EXPECT_NEAR(h[0].center.y(), 70, 1.0);
  EXPECT_NEAR(static_cast<double>(h[0].points), 3.14159 * 36, 15);
  EXPECT_NEAR(h[0].radius, 6, 1.0);
}

TEST(ScanHints, FindsPointsNoSurfaceExplains) {
  Scene s = plates();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 300; ++i) {  // a blob of clutter above the plate
    s.positions.push_back({50 + u(rng), 20 + u(rng), 10 + u(rng)});
    s.labels.push_back(-1);
    s.residuals.push_back(0);
  }
  const auto h = hints(s);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].kind, "unexplained");
  EXPECT_EQ(h[0].points, 300u);
  // 300 points uniform in a cube of side 6: the centroid scatters by 6 / sqrt(12 * 300) = 0.1 per
  // axis; 0.5 is five times that.
  EXPECT_NEAR((h[0].center - Eigen::Vector3d(50, 20, 10)).norm(), 0, 0.5);
}

TEST(ScanHints, FindsASparseFaceAndAnInferredOne) {
  Scene s = plates();
  // Face 1 keeps one point in ten: 10% of the typical density.
  std::vector<Eigen::Vector3d> p;
  std::vector<int> l;
  std::vector<double> r;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < s.positions.size(); ++i)
    if (s.labels[i] == 0 || i % 10 == 0) {
      p.push_back(s.positions[i]);
      l.push_back(s.labels[i]);
      r.push_back(s.residuals[i]);
      kept += s.labels[i] == 1;
    }
  s.positions = p, s.labels = l, s.residuals = r;
  s.report.faces[1].points = kept;
  // A third face (a closing plane) that no point saw.
  ReportFace closing;
  closing.surface = Plane{{0, 0, -5}, {0, 0, -1}};
  closing.area = 100;
  closing.inferred = true;
  s.report.faces.push_back(closing);
  const int v = static_cast<int>(s.mesh.vertices.size());
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0, 0, -5), {10, 0, -5}, {10, 10, -5}}) {
    s.mesh.vertices.push_back(q);
    s.mesh.normals.push_back({0, 0, -1});
  }
  s.mesh.triangles.push_back({v, v + 2, v + 1});
  s.mesh.triangle_face.push_back(s.mesh.faces++);
  s.model_faces.push_back(2);

  const auto h = hints(s);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].kind, "inferred");
  EXPECT_EQ(h[0].face, 2);
  // The closing triangle's centroid, and the 40 x 40 face's at x = 220 below: exact up to rounding.
  EXPECT_NEAR((h[0].center - Eigen::Vector3d(20.0 / 3, 10.0 / 3, -5)).norm(), 0, 1e-9);
  EXPECT_EQ(h[1].kind, "low_density");
  EXPECT_EQ(h[1].face, 1);
  EXPECT_NEAR(h[1].center.x(), 220, 1e-9);
  EXPECT_NE(h[1].note.find("10%"), std::string::npos) << h[1].note;
}

}  // namespace
}  // namespace c2c::report
