#include "c2c/synth/sample_model.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "c2c/core/error.h"
#include "c2c/export/write_shape.h"
#include "c2c/synth/model_library.h"
#include "test_util.h"

namespace c2c {
namespace {

TEST(ModelLibrary, EveryPartIsAValidClosedSolidAndSurvivesStep) {
  test::TempDir dir;
  const auto& lib = synth::model_library();
  // synth/model_library.cpp has 28 analytic parts, 6 free-form ones and 9 of the tier of many
  // faces (2026-12-22); the counts are floors.
  EXPECT_GE(lib.size(), 43u);
  EXPECT_GE(std::count_if(lib.begin(), lib.end(), [](const auto& m) { return m.free_form; }), 6);
  for (const auto& m : lib) {
    const Shape s = synth::build_model(m.name);
    const ShapeSummary sum = s.summary();
    EXPECT_TRUE(sum.valid) << m.name;
    EXPECT_TRUE(sum.closed) << m.name;
    EXPECT_EQ(sum.solids, 1) << m.name;
    EXPECT_GT(sum.volume, 0) << m.name;
    const auto path = dir / (m.name + ".step");
    write_shape(path, s);
    const ShapeSummary back = read_cad(path).summary();
    EXPECT_EQ(back.faces, sum.faces) << m.name;
    // The same exact surfaces read back: 1e-6 relative covers the reals as STEP prints them.
    EXPECT_NEAR(back.volume, sum.volume, 1e-6 * sum.volume) << m.name;
  }
  EXPECT_THROW(synth::build_model("no such part"), Error);
}

// The tier of many faces (issue 23): each name ends in the part's face count, and the tier spans
// 10 to 400 faces for the scaling curve.
TEST(ModelLibrary, ManyFaceTierHasTheFaceCountsItsNamesSay) {
  int tier = 0, most = 0, fewest = 1 << 30;
  for (const auto& m : synth::model_library()) {
    if (!m.complex) continue;
    ++tier;
    const int faces = std::stoi(m.name.substr(m.name.rfind('_') + 1));
    EXPECT_EQ(synth::build_model(m.name).summary().faces, faces) << m.name;
    most = std::max(most, faces);
    fewest = std::min(fewest, faces);
  }
  EXPECT_GE(tier, 9);
  EXPECT_EQ(fewest, 10);
  EXPECT_EQ(most, 400);
}

TEST(SampleModel, PointsLieOnTheirFacesWithOutwardNormals) {
  const Shape model = synth::build_model("counterbore");
  const synth::ModelScan scan = synth::sample_model(model, {.points = 20000, .seed = 3});
  ASSERT_EQ(scan.cloud.size(), 20000u);
  const auto& gt = scan.truth;
  // Planes and cylinders integrate exactly: 1e-6 of ~44,000 mm^3 is rounding.
  EXPECT_NEAR(gt.volume, 60 * 40 * 20 - M_PI * 36 * 20 - M_PI * (121 - 36) * 6, 1e-6);
  std::map<int, int> per_face;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const int f = gt.face[i];
    ASSERT_GE(f, 0);
    ++per_face[f];
    const Surface& s = *gt.faces[f].surface;
    // Projected onto the exact surface: rounding, ~1e-14 at these coordinates.
    EXPECT_LT(std::abs(signed_distance(s, scan.cloud.positions[i])), 1e-9);
    // Outward: a small step along the normal leaves the solid (the block's inside is x in (0,
    // 60)...).
    const Eigen::Vector3d out = scan.cloud.positions[i] + 0.01 * scan.cloud.normals[i];
    const Eigen::Vector3d in = scan.cloud.positions[i] - 0.01 * scan.cloud.normals[i];
    auto inside = [](const Eigen::Vector3d& p) {
      const double r = std::hypot(p.x() - 30, p.y() - 20);
      return p.x() > 0 && p.x() < 60 && p.y() > 0 && p.y() < 40 && p.z() > 0 && p.z() < 20 &&
             r > 6 && !(p.z() > 14 && r < 11);
    };
    EXPECT_FALSE(inside(out)) << i;
    EXPECT_TRUE(inside(in)) << i;
  }
  // Area-uniform: each face gets its share of the points.
  double total_area = 0;
  for (const auto& f : gt.faces) total_area += f.area;
  for (const auto& f : gt.faces) {
    const double expected = 20000 * f.area / total_area;
    // A face's count is binomial, sd ~sqrt(expected): 4 sd, and 1 more for the smallest faces.
    EXPECT_NEAR(per_face[f.id], expected, 4 * std::sqrt(expected) + 1) << "face " << f.id;
  }
}

TEST(SampleModel, NoiseOutliersAndDeterminism) {
  const Shape model = synth::build_model("sphere");
  const synth::ModelSampleOptions opt{.points = 10000, .noise = 0.01, .outliers = 0.05, .seed = 9};
  const synth::ModelScan a = synth::sample_model(model, opt);
  const synth::ModelScan b = synth::sample_model(model, opt);
  EXPECT_EQ(a.cloud.positions, b.cloud.positions);
  EXPECT_EQ(a.truth.face, b.truth.face);
  const long outliers = std::count(a.truth.face.begin(), a.truth.face.end(), -1);
  // Outliers: llround(0.05 x 10,000) = 500.
  EXPECT_EQ(outliers, 500);
  // Radial noise of the inliers: sigma = 1% of the diagonal (about 86.6 for a sphere of radius 25).
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < a.cloud.size(); ++i)
    if (a.truth.face[i] >= 0) {
      const double d = a.cloud.positions[i].norm() - 25;
      sum += d * d;
      ++n;
    }
  // An rms over n normal samples scatters by 1/sqrt(2n) of itself (under 1% here): 5% is a floor.
  EXPECT_NEAR(std::sqrt(sum / n), 0.01 * a.truth.diagonal, 0.05 * 0.01 * a.truth.diagonal);
  // Shuffled: the labels are not in face order.
  const synth::ModelScan c =
      synth::sample_model(synth::build_model("block"), {.points = 1000, .seed = 1});
  EXPECT_FALSE(std::is_sorted(c.truth.face.begin(), c.truth.face.end()));
}

}  // namespace
}  // namespace c2c
