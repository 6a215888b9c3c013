// Scenes: library parts on a table become one object each, the table the support, each object
// a solid of its own where the views show enough of it; a part on its own stays one part.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "c2c/eval/scene_metrics.h"
#include "c2c/eval/solid_metrics.h"
#include "c2c/pipeline/convert.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/scene_model.h"
#include "c2c/synth/virtual_scanner.h"

namespace c2c {
namespace {

struct SceneScan {
  synth::SceneModel scene;
  synth::ModelScan scan;
  std::vector<int> object;  // per point: its part, -1 on the table, -2 on nothing
};

SceneScan scan_scene(const std::vector<std::string>& parts, double gap, int views,
                     synth::SensorModel sensor, std::uint64_t seed) {
  SceneScan s{synth::build_scene(parts, gap), {}, {}};
  s.scan = synth::scan_model(s.scene.shape, synth::turntable_views(views),
                             {.width = 240,
                              .height = 240,
                              .range_noise = 0.001,
                              .sensor = sensor,
                              .table = true,
                              .seed = seed});
  for (int f : s.scan.truth.face)
    s.object.push_back(f == s.scan.truth.support ? -1 : f >= 0 ? s.scene.part_of_face.at(f) : -2);
  return s;
}

PointCloud positions_only(const PointCloud& cloud) {
  PointCloud c;
  c.positions = cloud.positions;
  c.grid = cloud.grid;
  c.sensor_origin = cloud.sensor_origin;
  return c;
}

eval::SceneMetrics object_metrics(const SceneScan& s, const ConvertResult& r) {
  return eval::evaluate_scene(s.object, r.scene->object_of, 200);
}

// One depth-camera view of three parts apart on a table: the table is the support, each part
// an object.
TEST(Scene, PartsApartOnATableAreOneObjectEach) {
  const SceneScan s = scan_scene({"block", "cylinder", "stepped_shaft"}, 0.3, 1,
                                 synth::SensorModel::kDepthCamera, 3);
  const ConvertResult r = convert_scan(positions_only(s.scan.cloud));
  ASSERT_TRUE(r.scene);
  ASSERT_EQ(r.objects.size(), 3u);
  const eval::SceneMetrics m = object_metrics(s, r);
  EXPECT_EQ(m.objects, 3);
  EXPECT_EQ(m.found, 3);
  EXPECT_GT(m.mean_iou, 0.95);
  // The support is the table: its points, and its plane z = 0 with the normal up.
  EXPECT_GT(m.support_iou, 0.95);
  EXPECT_GT(r.scene->plane.normal.z(), 0.999);
  const auto& support = r.segmentation.faces[r.scene->support];
  ASSERT_TRUE(support.surface && std::holds_alternative<Plane>(*support.surface));
  EXPECT_EQ(r.segmentation.labels[support.points.front()], r.scene->support);
  const report::ConversionReport rep = conversion_report(r);
  ASSERT_TRUE(rep.support);
  EXPECT_EQ(rep.support->face, r.scene->support);
  ASSERT_EQ(rep.objects.size(), 3u);
  for (const report::ObjectReport& o : rep.objects) EXPECT_GT(o.points, 1000u);
}

// A box pushed against a taller block touches it along a concave crease, and both stand on the
// table: still two objects. (Two equal boxes pushed together flush are one box to any scanner.)
TEST(Scene, PartsThatTouchAreSplitAtTheConcaveCrease) {
  const SceneScan s = scan_scene({"cone_pocket", "block"}, 0, 1, synth::SensorModel::kIdeal, 4);
  const ConvertResult r = convert_scan(positions_only(s.scan.cloud));
  ASSERT_TRUE(r.scene);
  ASSERT_EQ(r.objects.size(), 2u);
  const eval::SceneMetrics m = object_metrics(s, r);
  EXPECT_EQ(m.found, 2);
  EXPECT_GT(m.mean_iou, 0.9);
}

// Two parts in a row, as wide as each other: a plane passes through the sides of both, and the
// segmentation makes them one face. Each object gets that face's points on it: the L-bracket's
// end faces are what join its two plates (which meet at a concave crease) into one object.
TEST(Scene, APlaneThroughTwoPartsInARowIsAFaceOfEach) {
  const SceneScan s =
      scan_scene({"l_bracket", "counterbore"}, 0.3, 3, synth::SensorModel::kIdeal, 7);
  const ConvertResult r = convert_scan(positions_only(s.scan.cloud));
  ASSERT_TRUE(r.scene);
  const eval::SceneMetrics m = object_metrics(s, r);
  EXPECT_EQ(m.found, 2);
  EXPECT_GT(m.mean_iou, 0.95);
  ASSERT_EQ(r.objects.size(), 2u);
  // Each part in one object: the L-bracket's end faces with its plates.
  for (std::size_t part = 0; part < s.scene.parts.size(); ++part) {
    std::vector<std::size_t> votes(r.objects.size(), 0);
    std::size_t placed = 0;
    for (std::size_t i = 0; i < s.object.size(); ++i)
      if (s.object[i] == int(part) && r.scene->object_of[i] >= 0)
        ++votes[r.scene->object_of[i]], ++placed;
    EXPECT_GT(*std::max_element(votes.begin(), votes.end()), placed * 95 / 100) << part;
  }
}

// One view of two parts on a table, and the floor below the table beyond its far edge with more
// points than the parts: what lies beyond the table's outline is neither under nor on it. Counted
// against the table's plane as a whole, the floor made the table's far side "up" and most of the
// other points "below" it: no support.
TEST(Scene, TheFloorBeyondTheTableIsNotUnderIt) {
  const SceneScan s = scan_scene({"block", "cylinder"}, 0.3, 1, synth::SensorModel::kIdeal, 8);
  PointCloud cloud = positions_only(s.scan.cloud);
  cloud.grid.reset();
  std::vector<int> object = s.object;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  std::size_t table = 0;
  for (std::size_t i = 0; i < object.size(); ++i)
    if (object[i] == -1) {
      lo = lo.cwiseMin(cloud.positions[i].head<2>());
      hi = hi.cwiseMax(cloud.positions[i].head<2>());
      ++table;
    }
  const std::size_t parts =
      std::count_if(object.begin(), object.end(), [](int o) { return o >= 0; });
  const Eigen::Vector2d size = hi - lo;
  const double step = std::sqrt(size.x() * size.y() / double(table));
  std::size_t floor = 0;
  for (double x = hi.x() + 0.1 * size.x(); x < hi.x() + size.x(); x += step)
    for (double y = lo.y(); y < hi.y(); y += step, ++floor) {
      cloud.positions.emplace_back(x, y, -0.5 * size.x());
      object.push_back(-2);
    }
  ASSERT_GT(floor, parts);
  const ConvertResult r = convert_scan(cloud);
  ASSERT_TRUE(r.scene);
  EXPECT_GT(r.scene->plane.normal.z(), 0.999);
  const eval::SceneMetrics m = eval::evaluate_scene(object, r.scene->object_of, 200);
  EXPECT_EQ(m.found, 2);
  EXPECT_GT(m.mean_iou, 0.95);
  EXPECT_GT(m.support_iou, 0.95);
  std::size_t on_nothing = 0;
  for (std::size_t i = object.size() - floor; i < object.size(); ++i)
    on_nothing += r.scene->object_of[i] == -2;
  EXPECT_EQ(on_nothing, floor);
}

// Three turntable views of two parts on a table: each object closes on the table's plane (its
// bottom, inferred) into a valid solid within 5% of the part's volume.
TEST(Scene, EachObjectClosesOnTheSupport) {
  const SceneScan s =
      scan_scene({"block_through_hole", "cylinder"}, 0.4, 3, synth::SensorModel::kIdeal, 5);
  const ConvertResult r = convert_scan(positions_only(s.scan.cloud));
  ASSERT_TRUE(r.scene);
  ASSERT_EQ(r.objects.size(), 2u);
  ASSERT_EQ(object_metrics(s, r).found, 2);
  EXPECT_TRUE(r.note.empty()) << r.note;
  for (const ConvertObject& o : r.objects) {
    ASSERT_TRUE(o.closed) << o.note;
    EXPECT_TRUE(o.valid);
    ASSERT_FALSE(o.inferred_faces.empty());  // at least the bottom
    // The object's part: the one most of its points belong to.
    std::vector<int> votes(s.scene.parts.size(), 0);
    for (PointId i : o.points)
      if (s.object[i] >= 0) ++votes[s.object[i]];
    const auto part = std::max_element(votes.begin(), votes.end()) - votes.begin();
    const eval::SolidMetrics sm = eval::compare_solids(s.scene.parts[part], o.model, 20000);
    EXPECT_LT(sm.volume_error, 0.05) << part;
  }
  // The model holds the objects' solids and nothing else; its volume is theirs.
  const ShapeSummary summary = r.model.summary();
  EXPECT_EQ(summary.solids, 2);
  EXPECT_NEAR(summary.volume, r.objects[0].mass.volume + r.objects[1].mass.volume,
              1e-9 * summary.volume);
}

// Three merged depth-camera views, positions only: no scanner position orients the normals, the
// rays through the scan's free space do. Away from the centroid (which lies above the table)
// would turn the table's normals down and find no support.
TEST(Scene, MergedViewsWithoutAScannerPositionFindTheSupport) {
  const SceneScan s =
      scan_scene({"block", "cylinder"}, 0.3, 3, synth::SensorModel::kDepthCamera, 6);
  PointCloud cloud = positions_only(s.scan.cloud);
  ASSERT_FALSE(cloud.grid || cloud.sensor_origin);
  const ConvertResult r = convert_scan(cloud);
  ASSERT_TRUE(r.scene);
  EXPECT_GT(r.scene->plane.normal.z(), 0.999);
  const eval::SceneMetrics m = object_metrics(s, r);
  EXPECT_GT(m.support_iou, 0.95);
  EXPECT_EQ(m.found, 2);
  EXPECT_GT(m.mean_iou, 0.95);
  EXPECT_EQ(r.objects.size(), 2u);
}

// One depth-camera view of a part alone, positions only: from one side the rays tell the sense of
// few faces, and turned round (a depth image seen from the opposite side has the same free
// space) a washer's top face would have the rest of it on the side it faces, as a table has; it
// is one part, no support.
TEST(Scene, OneViewOfAPartAloneWithoutAScannerPositionIsOnePart) {
  for (const char* part : {"washer", "block_through_hole"}) {
    const synth::ModelScan scan =
        synth::scan_model(synth::build_model(part), synth::turntable_views(1),
                          {.width = 240,
                           .height = 240,
                           .range_noise = 0.001,
                           .sensor = synth::SensorModel::kDepthCamera,
                           .seed = 7});
    PointCloud cloud;
    cloud.positions = scan.cloud.positions;
    const ConvertResult r = convert_scan(cloud);
    EXPECT_FALSE(r.scene) << part;
  }
}

// Three views of a washer alone, from above: its top face has the rest of it on one side, as a
// table has what stands on it, but the rays through its walls say its normals point up, away
// from the rest: no support.
TEST(Scene, APartsTopFaceIsNoSupportForItsWalls) {
  const Shape model = synth::build_model("washer");
  const synth::ModelScan scan =
      synth::scan_model(model, synth::turntable_views(3), {.width = 240, .height = 240, .seed = 7});
  const ConvertResult r = convert_scan(positions_only(scan.cloud));
  EXPECT_FALSE(r.scene);
  EXPECT_TRUE(r.solid.closed) << r.note;
}

// A part sampled all round has no support (its bottom face lies under the rest of it): one part,
// exactly as with the scene search off.
TEST(Scene, APartOnItsOwnIsOnePart) {
  const Shape model = synth::build_model("block_through_hole");
  const synth::ModelScan scan = synth::sample_model(model, {.points = 30000, .noise = 0.002});
  const ConvertResult r = convert_scan(positions_only(scan.cloud));
  EXPECT_FALSE(r.scene);
  EXPECT_TRUE(r.objects.empty());
  ConvertOptions one;
  one.scene = false;
  const ConvertResult single = convert_scan(positions_only(scan.cloud), one);
  EXPECT_EQ(r.segmentation.labels, single.segmentation.labels);
  EXPECT_EQ(r.model.summary().faces, single.model.summary().faces);
}

}  // namespace
}  // namespace c2c
