// The labelled Kinect scenes of mOSD (../shared/data/real/mosd: labels 1-9 the table, 20-29 the
// first object, 30-39 the second, ...) converted end to end: the table is the support and every
// object of 500 points or more is found, with a mean object IoU of at least 0.90 (issue 19).
#include <gtest/gtest.h>

#include "c2c/eval/scene_metrics.h"
#include "c2c/io/read_scan.h"
#include "c2c/pipeline/convert.h"
#include "test_util.h"

namespace c2c {
namespace {

class RealScene : public ::testing::TestWithParam<std::string> {};

TEST_P(RealScene, ObjectsAndSupportAreFound) {
  C2C_REQUIRE_SHARED("real/mosd/" + GetParam() + ".pcd");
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
  // What the report calls a solid is one.
  for (const ConvertObject& o : r.objects)
    if (o.closed) EXPECT_EQ(o.model.summary().solids > 0 && o.model.summary().valid, o.valid);
}

INSTANTIATE_TEST_SUITE_P(Mosd, RealScene,
                         ::testing::Values("learn33", "test2", "test31", "test38"));

}  // namespace
}  // namespace c2c
