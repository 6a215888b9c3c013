// The conversion pipeline on scans that do and do not surround the part: closed solids with
// inferred faces from a turntable, open faces with approximate edges from one range image.
#include "c2c/pipeline/convert.h"

#include <gtest/gtest.h>

#include <random>

#include "c2c/core/draws.h"
#include "c2c/eval/solid_metrics.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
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
  ASSERT_EQ(r.inferred_faces.size(), 1u);
  EXPECT_GT(std::abs(std::get<Plane>(r.inferred_faces[0]).normal.z()), 0.999);  // the bottom
  EXPECT_TRUE(r.face_inferred.back());
  const eval::SolidMetrics m = eval::compare_solids(model, r.model, 20000);
  EXPECT_LT(m.volume_error, 0.03);
  EXPECT_EQ(m.faces, m.model_faces);
  ASSERT_FALSE(r.edges.empty());
  for (const SolidEdge& e : r.edges) EXPECT_NE(e.kind, EdgeKind::kApproximate);
  const report::ConversionReport rep = conversion_report(r);
  EXPECT_TRUE(rep.solid.closed);
  EXPECT_TRUE(rep.faces.back().inferred);
  EXPECT_EQ(rep.faces.back().points, 0u);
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
  EXPECT_TRUE(r.snap.relations.empty());
  EXPECT_TRUE(r.solid.shape.is_null());
  EXPECT_NE(r.note.find("engineering surfaces"), std::string::npos) << r.note;
  std::size_t on_surface = 0;  // the rest is unassigned or in unknown regions
  for (int l : r.segmentation.labels) on_surface += l >= 0 && r.segmentation.faces[l].surface;
  EXPECT_LT(on_surface, c.size() / 2);
}

// Same input, same output.
TEST(Convert, IsDeterministic) {
  const auto scan = synth::sample_model(synth::build_model("filleted_block"),
                                        {.points = 20000, .noise = 0.002, .seed = 9});
  const ConvertResult a = convert_scan(positions_only(scan)),
                      b = convert_scan(positions_only(scan));
  EXPECT_EQ(a.segmentation.labels, b.segmentation.labels);
  EXPECT_EQ(a.snap.relations.size(), b.snap.relations.size());
  EXPECT_EQ(a.solid.mass.volume, b.solid.mass.volume);
}

}  // namespace
}  // namespace c2c
