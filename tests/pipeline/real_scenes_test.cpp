// The labelled Kinect scenes of mOSD (../shared/data/real/mosd: labels 1-9 the table, 20-29 the
// first object, 30-39 the second, ...) converted end to end: the table is the support and every
// object of 500 points or more is found, with a mean object IoU of at least 0.90 (issue 19).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <string>

#include "c2c/brep/shape.h"
#include "c2c/eval/scene_metrics.h"
#include "c2c/export/write_shape.h"
#include "c2c/io/read_scan.h"
#include "c2c/pipeline/convert.h"
#include "test_util.h"

namespace c2c {
namespace {

// A scene and how many of its objects close today (2026-12-25: every object of test31, two of
// test38's three, five of learn33's six; test2's two boxes stay open, see BENCHMARKS.md): fewer
// is a regression. (test38's round tub closed as a torus-sided solid until its side became the
// cylinder it is; closed on the table, 46% of that solid's area is inferred, over the 45% allowed.)
struct MosdScene {
  std::string name;
  std::size_t closed = 0;
};

void PrintTo(const MosdScene& s, std::ostream* os) { *os << s.name; }

class RealScene : public ::testing::TestWithParam<MosdScene> {};

TEST_P(RealScene, ObjectsAndSupportAreFound) {
  C2C_REQUIRE_SHARED("real/mosd/" + GetParam().name + ".pcd");
  const PointCloud cloud = io::read_scan(shared_file);
  const std::vector<double>& label = cloud.attributes.at("label");
  std::vector<int> truth;
  for (double l : label) truth.push_back(l >= 20 ? int(l) / 10 - 2 : l >= 1 ? -1 : -2);
  const ConvertResult r = convert_scan(cloud);
  ASSERT_TRUE(r.scene) << r.note;
  const eval::SceneMetrics m = eval::evaluate_scene(truth, r.scene->object_of, 500);
  EXPECT_GE(m.objects, 2);
  EXPECT_EQ(m.found, m.objects);
  EXPECT_GE(m.mean_iou, 0.90);
  EXPECT_GE(m.support_iou, 0.90);
  // What the conversion calls an object's solid is one, as a CAD program reading it finds it: one
  // valid closed solid of the volume reported.
  test::TempDir dir;
  std::size_t closed = 0;
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    const ConvertObject& o = r.objects[k];
    if (!o.closed) continue;
    ++closed;
    const auto path = dir / ("object-" + std::to_string(k) + ".step");
    write_shape(path, o.model);
    const ShapeSummary s = read_cad_summary(path);
    EXPECT_EQ(s.solids, 1) << "object " << k;
    EXPECT_TRUE(s.valid && s.closed) << "object " << k;
    EXPECT_GT(o.mass.volume, 0) << "object " << k;
    EXPECT_NEAR(s.volume, o.mass.volume, 1e-4 * o.mass.volume) << "object " << k;
  }
  EXPECT_GE(closed, GetParam().closed);
}

INSTANTIATE_TEST_SUITE_P(Mosd, RealScene,
                         ::testing::Values(MosdScene{"learn33", 5}, MosdScene{"test2", 0},
                                           MosdScene{"test31", 3}, MosdScene{"test38", 2}),
                         [](const auto& info) { return info.param.name; });

// CurvSurf's sample (../shared/data/real/curvsurf/sample.xyz: a table with a pipe, a paper cone,
// a ball and an elbow on it), positions only, one side seen: nothing in the file says which way is
// out, the table settles it. Counted from the file (2026-12-18): the table holds about 69% of the
// points, the objects 100 to 1200 each.
TEST(RealScene, OneSideSeenWithoutAScannerPosition) {
  C2C_REQUIRE_SHARED("real/curvsurf/sample.xyz");
  const PointCloud cloud = io::read_scan(shared_file);
  ASSERT_FALSE(cloud.grid || cloud.sensor_origin || cloud.has_normals());
  const ConvertResult r = convert_scan(cloud);
  ASSERT_TRUE(r.scene) << r.note;
  EXPECT_GT(r.segmentation.faces[r.scene->support].points.size(), cloud.size() / 2);
  const auto large = std::count_if(r.scene->objects.begin(), r.scene->objects.end(),
                                   [](const SceneObject& o) { return o.points.size() >= 300; });
  EXPECT_GE(large, 3);
}

// The same scan's curved objects (issue 18): the elbow is one torus and the ball one sphere, and
// at most ten faces hold 0.5% of the points or more. Its elbow came out as two tori of different
// radii (7.6% and 3.7% of the points, measured 2026-12-25), each fitted below the noise on its own
// points, until two large curved faces that one surface explains within the noise became one.
TEST(RealScene, CurvedObjectsAreOneFaceEach) {
  C2C_REQUIRE_SHARED("real/curvsurf/sample.xyz");
  const PointCloud cloud = io::read_scan(shared_file);
  const ConvertResult r = convert_scan(cloud);
  int tori = 0, spheres = 0, large = 0;
  for (const SegmentFace& f : r.segmentation.faces) {
    if (f.points.size() * 200 < cloud.size()) continue;
    ++large;
    if (!f.surface || f.points.size() * 100 < cloud.size()) continue;
    tori += kind_of(*f.surface) == SurfaceKind::kTorus;
    spheres += kind_of(*f.surface) == SurfaceKind::kSphere;
    if (kind_of(*f.surface) == SurfaceKind::kTorus) {
      EXPECT_GT(f.points.size() * 10, cloud.size());
    }
  }
  EXPECT_EQ(tori, 1);
  EXPECT_EQ(spheres, 1);
  EXPECT_LE(large, 10);
}

// One cardboard box (../shared/data/real/pyransac3d-boxes/caixa.ply, a single RGB-D view of its
// top and two sides): what a person sees is three planes. Its sides are dented and the camera's
// error is shared over whole faces, so fragments of a side follow that error with curved kinds
// until the scan is segmented with twice the passes' noise, and twice that, which the faces still
// show (issue 18: every face of 2% of the points or more a plane, at most eight of them; measured
// 2026-12-22: the three sides, with 97% of the points, where the passes alone gave 63 faces, 9
// of 2% or more, 2 of them planes).
TEST(RealScan, CardboardBoxIsItsThreeVisiblePlanes) {
  C2C_REQUIRE_SHARED("real/pyransac3d-boxes/caixa.ply");
  const PointCloud cloud = io::read_scan(shared_file);
  const ConvertResult r = convert_scan(cloud);
  std::size_t large = 0, on_large = 0;
  for (const SegmentFace& f : r.segmentation.faces) {
    if (f.points.size() * 50 < cloud.size()) continue;
    ++large;
    on_large += f.points.size();
    ASSERT_TRUE(f.surface);
    EXPECT_EQ(kind_of(*f.surface), SurfaceKind::kPlane) << f.points.size() << " points";
  }
  EXPECT_EQ(large, 3u);
  EXPECT_GT(on_large, cloud.size() * 95 / 100);
}

// PCL's mug scene (../shared/data/real/pcl-mug: a stereo camera's view of a mug on a table, the
// floor beyond the table's edge): a scene whose support is the table, and the mug's body one
// cylinder standing on it, of the 0.039-m radius PCL's cylinder tutorial finds, within 3 mm
// (issue 18): the largest face of the largest object, no other face of that object a cylinder of
// that radius. Measured 2026-12-25: 38.4 mm over 9,534 of the object's 15,448 points. The floor
// (70k points, below the table's plane but outside its outline) had made the table's far side its
// top and failed the support; then the body was a torus of 0.8-m major radius, a cylinder the
// stereo error bent.
TEST(RealScan, MugBodyIsOneCylinderOnTheTable) {
  C2C_REQUIRE_SHARED("real/pcl-mug/table_scene_mug_stereo_textured.pcd");
  const PointCloud cloud = io::read_scan(shared_file);
  const ConvertResult r = convert_scan(cloud);
  ASSERT_TRUE(r.scene) << r.note;
  // The table: the largest face, a plane of half the points.
  const SegmentFace& support = r.segmentation.faces[r.scene->support];
  EXPECT_GT(support.points.size() * 2, cloud.size());
  ASSERT_FALSE(r.scene->objects.empty());
  const SceneObject& mug = r.scene->objects.front();
  int body = -1, mug_radius = 0;
  for (int f : mug.faces) {
    const SegmentFace& face = r.segmentation.faces[f];
    if (body < 0 || face.points.size() > r.segmentation.faces[body].points.size()) body = f;
    const Cylinder* c = face.surface ? std::get_if<Cylinder>(&*face.surface) : nullptr;
    mug_radius += c && std::abs(c->radius - 0.039) < 0.003;
  }
  ASSERT_GE(body, 0);
  const SegmentFace& face = r.segmentation.faces[body];
  ASSERT_TRUE(face.surface && std::holds_alternative<Cylinder>(*face.surface));
  EXPECT_GT(face.points.size() * 2, mug.points.size());
  const Cylinder& c = std::get<Cylinder>(*face.surface);
  EXPECT_NEAR(c.radius, 0.039, 0.003);
  EXPECT_GT(std::abs(c.axis_dir.dot(r.scene->plane.normal)), std::cos(5 * std::numbers::pi / 180));
  EXPECT_EQ(mug_radius, 1);
}

}  // namespace
}  // namespace c2c
