// build_solid from the library parts' exact surfaces and their exact oriented samples: what the
// B-rep stage does when segmentation and fitting are perfect.
#include "c2c/brep/solid.h"

#include <gtest/gtest.h>

#include <map>

#include "c2c/brep/face_analysis.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"

namespace c2c {
namespace {

struct ExactInput {
  std::vector<SolidFace> faces;
  SolidOptions options;
  synth::GroundTruth truth;
};

// One SolidFace per surface group of the model, with the points sampled on it.
ExactInput exact_input(const std::string& model, std::size_t points) {
  const Shape shape = synth::build_model(model);
  synth::ModelSampleOptions so;
  so.points = points;
  synth::ModelScan scan = synth::sample_model(shape, so);
  ExactInput in;
  std::map<int, int> face_of_group;
  for (const FaceInfo& f : scan.truth.faces)
    if (f.surface && !face_of_group.count(f.group)) {
      face_of_group[f.group] = static_cast<int>(in.faces.size());
      in.faces.push_back({*f.surface, {}, {}});
    }
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const int g = scan.truth.group[i];
    if (g < 0 || !face_of_group.count(g)) continue;
    SolidFace& f = in.faces[face_of_group[g]];
    f.points.push_back(scan.cloud.positions[i]);
    f.normals.push_back(scan.cloud.normals[i]);
  }
  in.options.density = static_cast<double>(points) / scan.truth.area;
  in.truth = std::move(scan.truth);
  return in;
}

class ExactSolid : public ::testing::TestWithParam<std::string> {};

TEST_P(ExactSolid, ClosedValidWithTheModelsVolume) {
  const ExactInput in = exact_input(GetParam(), 20000);
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.repair.empty()) << r.repair;
  // Exact surfaces: the cells are the model's, off only by slivers no point lands on (see below).
  // 1e-3 and 2e-3 are regression floors (measured below them here), not derived bounds.
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
  EXPECT_NEAR(r.mass.area, in.truth.area, 2e-3 * in.truth.area);
  ASSERT_FALSE(r.faces.empty());
  if (in.faces.size() > 1) {
    ASSERT_FALSE(r.edges.empty()) << "faces meet along edges";
  }
  for (const SolidResultFace& f : r.faces) {
    EXPECT_GE(f.source, 0);
    // Every face has points, but CAD slivers (the cone pocket's 1-micron tip disk) too few.
    if (f.area > 1e-5 * in.truth.area) {
      EXPECT_FALSE(f.inferred) << "face on input " << f.source << ", area " << f.area;
    }
  }
  for (const SolidEdge& e : r.edges) EXPECT_NE(e.kind, EdgeKind::kApproximate);
}

// The tee is tested on its own below; free-form parts have no exact surface for their B-spline
// faces (pipeline/convert_test.cpp converts them); the tier of many faces has its own test.
std::vector<std::string> all_models() {
  std::vector<std::string> names;
  for (const auto& m : synth::model_library())
    if (m.name != "tee" && !m.free_form && !m.complex) names.push_back(m.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Library, ExactSolid, ::testing::ValuesIn(all_models()),
                         [](const auto& info) { return info.param; });

// Two crossing cylinders of equal radius meet in a singular curve (through UnifySameDomain the
// result failed BRepCheck and needed ShapeFix; the merge of pieces leaves it valid): the solid is
// right.
TEST(ExactSolid, TeeOfEqualCylindersIsRight) {
  const ExactInput in = exact_input("tee", 20000);
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.repair.empty()) << r.repair;  // valid as merged, without ShapeFix
  // Regression floors as in ClosedValidWithTheModelsVolume.
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
  EXPECT_NEAR(r.mass.area, in.truth.area, 2e-3 * in.truth.area);
}

// A part of 105 faces on 67 surfaces: a pocket's corner reaches its neighbours, not across the
// plate (the planes a row's or a column's walls share span it anyway). Every surface extended by
// 15% of the diagonal crosses the walls and corners of the pockets beside it: 368 cells
// (measured 2026-12-22); with the faces' own reach 212. The bound lies between: a regression
// floor, not a derived one.
TEST(ExactSolid, ManyFacesMeetTheirNeighboursOnly) {
  const ExactInput in = exact_input("pocket_plate_105", 40000);
  // The walls of a row of pockets, of a column, and all their floors share planes.
  ASSERT_EQ(in.faces.size(), 67u);
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.shape.summary().faces, 105);
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
  EXPECT_LT(r.cells, 260);
}

// The arrangement splits every surface where another crosses it: the L-bracket's inner planes cut
// its outer ones in two, and the slot's and the fillets' cylinders are cut by the planes they
// are tangent to. The solid has each surface's pieces merged back into one face, and nothing
// left to say about it. (The seam inside a fitted face: Library/SeamPart in convert_test.cpp.)
class MergedSolid : public ::testing::TestWithParam<std::string> {};

TEST_P(MergedSolid, OneFacePerSurface) {
  const ExactInput in = exact_input(GetParam(), 10000);
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.repair.empty()) << r.repair;
  EXPECT_EQ(r.faces.size(), in.faces.size());
  EXPECT_EQ(r.shape.summary().faces, static_cast<int>(in.faces.size()));
  for (const SolidResultFace& f : r.faces) EXPECT_GE(f.source, 0);
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
}

INSTANTIATE_TEST_SUITE_P(Library, MergedSolid,
                         ::testing::Values("l_bracket", "slot_block", "filleted_block"));

// No closed cell: one plane alone encloses nothing, and the result says so.
TEST(ExactSolid, LonePlaneGivesNoSolidAndAReason) {
  ExactInput in = exact_input("block", 5000);
  in.faces.resize(1);
  const SolidResult r = build_solid(in.faces, in.options);
  EXPECT_TRUE(r.shape.is_null());
  EXPECT_FALSE(r.note.empty());
}

// A face whose normals came out reversed (as propagation across a sharp edge leaves a bore) is
// read back the right way: the labelling picks the sense that makes the evidence consistent.
TEST(ExactSolid, ReversedFaceIsReadBack) {
  ExactInput in = exact_input("block_through_hole", 5000);
  for (SolidFace& f : in.faces)
    if (std::holds_alternative<Cylinder>(f.surface))
      for (auto& n : f.normals) n = -n;
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid && r.closed);
  EXPECT_GT(r.flipped_faces, 0);
  // As in ClosedValidWithTheModelsVolume: a regression floor, not a derived bound.
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
}

// A sphere face inside or beside the block, its points at the density of the block's.
SolidFace sphere_face(const ExactInput& in, const Eigen::Vector3d& centre, double radius,
                      double sense) {
  SolidFace f{Sphere{centre, radius}, {}, {}};
  const int n = static_cast<int>(in.options.density * 4 * 3.14159265358979 * radius * radius);
  for (int k = 0; k < n; ++k) {  // a Fibonacci sphere: even, deterministic
    const double z = 1 - (2 * k + 1.0) / n, rho = std::sqrt(1 - z * z), phi = 2.39996323 * k;
    const Eigen::Vector3d u(rho * std::cos(phi), rho * std::sin(phi), z);
    f.points.push_back(centre + radius * u);
    f.normals.push_back(sense * u);
  }
  return f;
}

// The block's centre and its smallest half extent.
std::pair<Eigen::Vector3d, double> middle(const ExactInput& in) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const SolidFace& f : in.faces)
    for (const Eigen::Vector3d& p : f.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return {(lo + hi) / 2, (hi - lo).minCoeff() / 2};
}

// A misfit sphere inside the block whose points face into it (a cavity's wall): a range scan
// cannot see a void, so the solid is the block, one solid, without it.
TEST(ExactSolid, EnclosedVoidIsFilled) {
  ExactInput in = exact_input("block", 20000);
  const auto [centre, half] = middle(in);
  in.faces.push_back(sphere_face(in, centre, 0.4 * half, -1));
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid && r.closed);
  EXPECT_EQ(r.shape.summary().solids, 1);
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
}

// A ball beside the block, apart from it: a part is one body, the one that holds most points.
TEST(ExactSolid, BodyApartFromThePartIsDropped) {
  ExactInput in = exact_input("block", 20000);
  const auto [centre, half] = middle(in);
  Eigen::Vector3d hi = centre;
  for (const SolidFace& f : in.faces)
    for (const Eigen::Vector3d& p : f.points) hi = hi.cwiseMax(p);
  in.faces.push_back(
      sphere_face(in, Eigen::Vector3d(hi.x() + half, centre.y(), centre.z()), 0.4 * half, 1));
  const SolidResult r = build_solid(in.faces, in.options);
  ASSERT_FALSE(r.shape.is_null()) << r.note;
  EXPECT_TRUE(r.valid && r.closed);
  EXPECT_EQ(r.shape.summary().solids, 1);
  EXPECT_EQ(r.dropped_bodies, 1);
  EXPECT_NEAR(r.mass.volume, in.truth.volume, 1e-3 * in.truth.volume);
}

}  // namespace
}  // namespace c2c
