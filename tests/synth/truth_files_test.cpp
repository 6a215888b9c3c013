// A synthetic scan's ground truth files: what synth writes, eval reads back whole; damage is a
// format error that names the file and the field or point.
#include "c2c/synth/truth_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <functional>

#include "c2c/core/error.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/virtual_scanner.h"
#include "test_util.h"

namespace c2c::synth {
namespace {

std::string error_of(const std::filesystem::path& txt, const std::filesystem::path& json) {
  try {
    read_truth(txt, json);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "read without an error";
  return {};
}

TEST(TruthFiles, ReadBackWhatSynthWrote) {
  test::TempDir dir;
  const ModelScan scan =
      sample_model(build_model("counterbore"), {.points = 3000, .outliers = 0.05, .seed = 3});
  const GroundTruth& gt = scan.truth;
  write_truth(gt, {"counterbore", 0, 0.05, 3}, dir / "s.gt.txt", dir / "s.gt.json");
  const GroundTruth back = read_truth(dir / "s.gt.txt", dir / "s.gt.json");
  EXPECT_EQ(back.face, gt.face);
  EXPECT_EQ(back.group, gt.group);
  EXPECT_NE(std::count(back.face.begin(), back.face.end(), -1), 0);  // the outliers came back as -1
  EXPECT_EQ(back.diagonal, gt.diagonal);
  EXPECT_EQ(back.volume, gt.volume);
  ASSERT_EQ(back.faces.size(), gt.faces.size());
  for (std::size_t i = 0; i < gt.faces.size(); ++i) {
    EXPECT_EQ(back.faces[i].id, gt.faces[i].id);
    EXPECT_EQ(back.faces[i].group, gt.faces[i].group);
    ASSERT_EQ(back.faces[i].surface.has_value(), gt.faces[i].surface.has_value());
    if (gt.faces[i].surface) {
      EXPECT_EQ(kind_of(*back.faces[i].surface), kind_of(*gt.faces[i].surface));
    }
  }
}

TEST(TruthFiles, TheTableComesBackAsTheSupport) {
  test::TempDir dir;
  const ModelScan scan = scan_model(build_model("block"), turntable_views(1),
                                    {.width = 48, .height = 48, .table = true});
  ASSERT_GE(scan.truth.support, 0);
  write_truth(scan.truth, {"block", 0, 0, 1}, dir / "s.gt.txt", dir / "s.gt.json");
  const GroundTruth back = read_truth(dir / "s.gt.txt", dir / "s.gt.json");
  EXPECT_EQ(back.support, scan.truth.support);
  EXPECT_NE(std::count(back.face.begin(), back.face.end(), back.support), 0);
  // Without a table there is no support.
  const ModelScan bare =
      scan_model(build_model("block"), turntable_views(1), {.width = 16, .height = 16});
  write_truth(bare.truth, {"block", 0, 0, 1}, dir / "b.gt.txt", dir / "b.gt.json");
  EXPECT_EQ(read_truth(dir / "b.gt.txt", dir / "b.gt.json").support, -1);
}

TEST(TruthFiles, DamageIsNamed) {
  test::TempDir dir;
  const ModelScan scan = sample_model(build_model("counterbore"), {.points = 500, .seed = 3});
  write_truth(scan.truth, {"counterbore", 0, 0, 3}, dir / "s.gt.txt", dir / "s.gt.json");
  const nlohmann::json good = nlohmann::json::parse(std::ifstream(dir / "s.gt.json"));
  auto with = [&](const std::function<void(nlohmann::json&)>& damage) {
    nlohmann::json j = good;
    damage(j);
    return test::write_file(dir / "bad.gt.json", j.dump());
  };
  const auto txt = dir / "s.gt.txt";
  EXPECT_NE(error_of(txt, with([](auto& j) { j["faces"][1]["id"] = j["faces"][0]["id"]; }))
                .find("faces[1].id: repeats"),
            std::string::npos);
  EXPECT_NE(error_of(txt, with([](auto& j) { j["faces"][0]["group"] = -3; }))
                .find("faces[0].group: -3 is not in"),
            std::string::npos);
  EXPECT_NE(
      error_of(txt, with([](auto& j) { j["diagonal"] = 0; })).find("diagonal: is not positive"),
      std::string::npos);
  EXPECT_NE(error_of(txt, with([](auto& j) { j["faces"][0]["type"] = "blob"; }))
                .find("unknown type 'blob'"),
            std::string::npos);
  EXPECT_NE(
      error_of(txt, with([](auto& j) { j["support"] = 999; })).find("support: is not a face's id"),
      std::string::npos);
  // A point of a face the json does not have.
  test::write_file(dir / "odd.gt.txt", "0 0\n999 0\n");
  EXPECT_NE(error_of(dir / "odd.gt.txt", dir / "s.gt.json").find("point 1 has face 999"),
            std::string::npos);
}

}  // namespace
}  // namespace c2c::synth
