// The conversion pipeline on scans that do and do not surround the part: closed solids with
// inferred faces from a turntable, open faces with approximate edges from one range image.
#include "c2c/pipeline/convert.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "../test_util.h"
#include "c2c/core/draws.h"
#include "c2c/eval/param_error.h"
#include "c2c/eval/segmentation_metrics.h"
#include "c2c/eval/solid_metrics.h"
#include "c2c/export/write_shape.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/sample_surface.h"
#include "c2c/synth/virtual_scanner.h"

namespace c2c {
namespace {

PointCloud positions_only(const synth::ModelScan& scan) {
  PointCloud c;
  c.positions = scan.cloud.positions;
  c.grid = scan.cloud.grid;
  c.sensor_origin = scan.cloud.sensor_origin;
  return c;
}

// Three turntable views never see the bottom: the solid closes with an inferred bottom plane.
TEST(Convert, TurntableScanClosesWithTheUnseenBottomInferred) {
  const Shape model = synth::build_model("block_through_hole");
  const auto scan =
      synth::scan_model(model, synth::turntable_views(3),
                        {.width = 160, .height = 160, .range_noise = 0.002, .seed = 2});
  const ConvertResult r = convert_scan(positions_only(scan));
  ASSERT_TRUE(r.note.empty()) << r.note;
  EXPECT_TRUE(r.solid.valid && r.solid.closed);
  ASSERT_EQ(r.faces.size(), r.segmentation.faces.size() + 1);  // one closing plane, the bottom
  ASSERT_TRUE(r.faces.back().surface);
  // The closing plane takes a fitted plane's normal (the top's) or the cross product of two
  // (brep/closure.cpp), off by far less than the 2.6 degrees 0.999 allows.
  const Plane& bottom = std::get<Plane>(*r.faces.back().surface);
  EXPECT_GT(std::abs(bottom.normal.z()), 0.999);
  // It lies where the sides' points end, z = 0, not at their lowest point, which the noise
  // (sigma 0.002 x 75 = 0.15 mm along the rays) carries below it (there it sat at -0.17 mm).
  EXPECT_NEAR(bottom.point.z(), 0.0, 0.1);
  EXPECT_TRUE(r.faces.back().inferred);
  // One face-id space: the model's faces, its edges and the relations all name faces with a
  // surface, the closing plane among them.
  auto names_a_surface = [&r](int id) {
    return id >= 0 && id < static_cast<int>(r.faces.size()) && r.faces[id].surface.has_value();
  };
  EXPECT_EQ(r.model_face_ids.size(), static_cast<std::size_t>(r.model.summary().faces));
  for (int id : r.model_face_ids) EXPECT_TRUE(names_a_surface(id)) << id;
  EXPECT_NE(std::find(r.model_face_ids.begin(), r.model_face_ids.end(),
                      static_cast<int>(r.faces.size()) - 1),
            r.model_face_ids.end());
  for (const SolidEdge& e : r.edges)
    EXPECT_TRUE(names_a_surface(e.face_a) && names_a_surface(e.face_b));
  for (const Relation& x : r.relations) EXPECT_TRUE(names_a_surface(x.a) && names_a_surface(x.b));
  EXPECT_TRUE(r.solid.edges.empty());  // they are the model's edges now, not a second copy
  const eval::SolidMetrics m = eval::compare_solids(model, r.model, 20000);
  // Each 0.1 mm the bottom is off changes the volume (44,000 mm^3, 2,200 mm^2 of bottom) by 0.5%.
  EXPECT_LT(m.volume_error, 0.01);
  EXPECT_EQ(m.faces, m.model_faces);
  ASSERT_FALSE(r.edges.empty());
  for (const SolidEdge& e : r.edges) EXPECT_NE(e.kind, EdgeKind::kApproximate);
  const report::ConversionReport rep = conversion_report(r);
  EXPECT_TRUE(rep.solid.closed);
  EXPECT_TRUE(rep.faces.back().inferred);
  EXPECT_EQ(rep.faces.back().points, 0u);
}

// Three depth-camera views, each shifted by its own warp, see a washer's top as layers up to a
// few tenths of a millimetre apart. Layers that face the same way are one face (two walls face
// apart): split into two, the top had two planes and the solid did not close (was 5 faces for
// 4, open).
TEST(Convert, WarpedViewsOfOneFaceGiveOneFace) {
  const Shape model = synth::build_model("washer");
  const auto scan = synth::scan_model(model, synth::turntable_views(3),
                                      {.width = 288,
                                       .height = 288,
                                       .range_noise = 0.002,
                                       .sensor = synth::SensorModel::kDepthCamera,
                                       .seed = 22});
  const ConvertResult r = convert_scan(positions_only(scan));
  ASSERT_TRUE(r.note.empty()) << r.note;
  EXPECT_TRUE(r.solid.valid && r.solid.closed);
  const eval::SolidMetrics m = eval::compare_solids(model, r.model, 20000);
  EXPECT_TRUE(m.valid && m.closed);
  EXPECT_EQ(m.faces, m.model_faces);
  EXPECT_LT(m.volume_error, 0.02);  // 0.86% measured
}

// One range image shows one side: no solid, faces bounded by the scan, edges approximate, and
// the report says why.
TEST(Convert, SingleViewGivesOpenFacesWithApproximateEdges) {
  const Shape model = synth::build_model("block");
  const auto scan =
      synth::scan_model(model, synth::turntable_views(1),
                        {.width = 200, .height = 200, .range_noise = 0.002, .seed = 3});
  ASSERT_TRUE(scan.cloud.grid.has_value());
  const ConvertResult r = convert_scan(positions_only(scan));
  EXPECT_FALSE(r.note.empty());
  const ShapeSummary s = r.model.summary();
  EXPECT_EQ(s.solids, 0);
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.faces, 3);  // the three faces a corner view sees
  ASSERT_FALSE(r.edges.empty());
  for (const SolidEdge& e : r.edges) EXPECT_EQ(e.kind, EdgeKind::kApproximate);
  const report::ConversionReport rep = conversion_report(r);
  EXPECT_FALSE(rep.solid.closed);
  EXPECT_FALSE(rep.solid.note.empty());
}

// A free-form sheet, which no analytic kind explains, is one B-spline face within 1.5 sigma and
// within 3 sigma of the true surface, not a patchwork of cylinders and tori (27 of them before
// B-splines); its patch in the STEP is a B-spline surface.
TEST(Convert, FreeFormSheetIsOneBSplineFace) {
  std::mt19937_64 rng(11);
  const Surface truth = synth::random_surface(SurfaceKind::kBSpline, 50, rng);
  const double sigma = 0.2;
  PointCloud cloud;
  cloud.positions = synth::sample_surface(truth, 1.0, 60000, sigma, rng).points;
  const ConvertResult r = convert_scan(cloud);
  const auto& faces = r.segmentation.faces;
  ASSERT_FALSE(faces.empty());
  const SegmentFace& big = *std::max_element(faces.begin(), faces.end(), [](auto& a, auto& b) {
    return a.points.size() < b.points.size();
  });
  ASSERT_TRUE(big.surface);
  EXPECT_EQ(kind_of(*big.surface), SurfaceKind::kBSpline) << big.kind_rule;
  EXPECT_GT(big.points.size(), 0.95 * 60000);
  EXPECT_LT(big.rms, 1.5 * sigma);
  EXPECT_LT(eval::compare_surfaces(*big.surface, truth, 1.0).position, 3 * sigma);
  const test::TempDir dir;
  write_shape(dir / "sheet.step", r.model);
  std::ifstream in(dir / "sheet.step");
  const std::string step((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(step.find("B_SPLINE_SURFACE"), std::string::npos);
}

// A free-form part whose B-spline face is a height field over its own plane (the panel's
// swelling top): 50k points, noise 0.2% of the diagonal; the free-form face comes out typed
// bspline, each true face is one face (mean IoU over 0.95, every kind right), and the solid
// closes, valid, within 1% of the model's volume. The knob, blade, bottle, blend and duct do so
// only on some scans or not at all yet (BENCHMARKS.md, 2026-12-21).
class FreeFormPart : public ::testing::TestWithParam<std::string> {};

TEST_P(FreeFormPart, ClosesWithItsBSplineFaces) {
  const Shape model = synth::build_model(GetParam());
  const synth::ModelScan scan =
      synth::sample_model(model, {.points = 50000, .noise = 0.002, .seed = 3});
  const ConvertResult r = convert_scan(positions_only(scan));
  eval::Labelled truth, pred;
  truth.labels = scan.truth.group;
  for (const FaceInfo& f : scan.truth.faces) {
    truth.surfaces[f.group] = f.surface;
    if (!f.surface) truth.free_form.insert(f.group);
  }
  pred.labels = r.segmentation.labels;
  for (std::size_t f = 0; f < r.segmentation.faces.size(); ++f)
    pred.surfaces[static_cast<int>(f)] = r.segmentation.faces[f].surface;
  const eval::SegmentationMetrics m = eval::evaluate_segmentation(truth, pred, scan.truth.diagonal);
  EXPECT_GT(m.mean_iou, 0.95) << GetParam();
  EXPECT_EQ(m.segments, m.groups) << GetParam();
  EXPECT_EQ(m.type_accuracy, 1.0) << GetParam();
  int free_form_truth = 0, bspline_faces = 0;
  for (const FaceInfo& f : scan.truth.faces) free_form_truth += !f.surface;
  for (const ConvertFace& f : r.faces)
    bspline_faces += f.surface && kind_of(*f.surface) == SurfaceKind::kBSpline;
  EXPECT_EQ(bspline_faces, free_form_truth);
  EXPECT_TRUE(r.solid.closed && r.solid.valid) << r.solid.note;
  EXPECT_NEAR(r.solid.mass.volume, scan.truth.volume, 0.01 * scan.truth.volume);
}

INSTANTIATE_TEST_SUITE_P(Library, FreeFormPart, ::testing::Values("panel"),
                         [](const auto& info) { return info.param; });

// Fitted cylinders have frames of their own: where a cylinder's seam fell inside its face, the
// solid kept that face in two pieces (pieces are not merged across a seam): 11 faces for the slot
// block's and the filleted block's 10 (solid_bench's scans, 2026-12-22). The arrangement puts
// each seam in the widest angle its face's points leave free.
class SeamPart : public ::testing::TestWithParam<std::pair<std::string, std::uint64_t>> {};

TEST_P(SeamPart, OneFacePerTrueFace) {
  const auto& [name, seed] = GetParam();
  const synth::ModelScan scan = synth::sample_model(
      synth::build_model(name), {.points = 100000, .noise = 0.002, .seed = seed});
  const ConvertResult r = convert_scan(positions_only(scan));
  ASSERT_TRUE(r.solid.closed && r.solid.valid) << r.solid.note;
  EXPECT_EQ(r.model.summary().faces, static_cast<int>(scan.truth.faces.size())) << r.solid.repair;
}

// Seeds as solid_bench gives them: 1 + the model's place in the library.
INSTANTIATE_TEST_SUITE_P(Library, SeamPart,
                         ::testing::Values(std::pair<std::string, std::uint64_t>{"slot_block", 7},
                                           std::pair<std::string, std::uint64_t>{"filleted_block",
                                                                                 9}),
                         [](const auto& info) { return info.param.first; });

// A random walk has no surfaces: a few chance planes at most, no snapping, no solid attempted,
// and the report says why (no run-away on fractal input).
TEST(Convert, RandomWalkIsNoPart) {
  PointCloud c;
  std::mt19937 rng(5);
  std::normal_distribution<double> step(0, 1);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 20000; ++i) c.positions.push_back(p += draw_vector(step, rng));
  ConvertOptions opt;
  opt.segment.time_limit_s = 10;
  const ConvertResult r = convert_scan(c, opt);
  EXPECT_TRUE(r.relations.empty());
  EXPECT_TRUE(r.solid.shape.is_null());
  EXPECT_NE(r.note.find("engineering surfaces"), std::string::npos) << r.note;
  std::size_t on_surface = 0;  // the rest is unassigned or in unknown regions
  for (int l : r.segmentation.labels) on_surface += l >= 0 && r.segmentation.faces[l].surface;
  // Not a geometric bound: chance planes take some points; half catches a run-away only.
  EXPECT_LT(on_surface, c.size() / 2);
}

// Same input, same output.
TEST(Convert, IsDeterministic) {
  const auto scan = synth::sample_model(synth::build_model("filleted_block"),
                                        {.points = 20000, .noise = 0.002, .seed = 9});
  const ConvertResult a = convert_scan(positions_only(scan)),
                      b = convert_scan(positions_only(scan));
  EXPECT_EQ(a.segmentation.labels, b.segmentation.labels);
  EXPECT_EQ(a.relations.size(), b.relations.size());
  EXPECT_EQ(a.solid.mass.volume, b.solid.mass.volume);
}

}  // namespace
}  // namespace c2c
