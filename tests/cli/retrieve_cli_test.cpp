// cloud2cad index and search end to end: a folder of models indexed (and re-indexed without
// reading anything again), a single range image found with its pose in text and JSON, from the
// scan and from a saved conversion; and the errors a user meets.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "c2c/synth/model_library.h"
#include "cli/cli_run.h"

namespace c2c {
namespace {

TEST(RetrieveCli, IndexesAFolderAndFindsTheScannedPart) {
  test::TempDir dir;
  CliRun r = run("models " + (dir / "lib").string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto index = dir / "lib.json";
  r = run("index " + (dir / "lib").string() + " -o " + index.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // `models` writes the parts of synth/model_library.cpp, one STEP file each.
  const std::string n = std::to_string(synth::model_library().size());
  EXPECT_NE(r.err.find(n + " added"), std::string::npos) << r.err;
  r = run("index " + (dir / "lib").string() + " -o " + index.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("0 added, 0 updated, " + n + " unchanged"), std::string::npos) << r.err;

  // One oblique range image of the flange.
  const auto scan = dir / "flange.ply";
  r = run("synth flange -o " + scan.string() + " --view 0.6,0.4,0.7 --noise 0.002 --seed 9", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("search " + scan.string() + " --library " + index.string() + " -k 3 --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["results"].empty());
  const auto& best = j["results"][0];
  EXPECT_EQ(std::filesystem::path(best["path"].get<std::string>()).filename(), "flange.step");
  EXPECT_LE(j["results"].size(), 3u);
  EXPECT_EQ(j["models"], synth::model_library().size());
  // The scan is in the model's own frame: the pose is the identity, up to the flange's four-fold
  // symmetry about its axis (z), which the result says it cannot tell apart.
  const auto& T = best["pose"];
  ASSERT_EQ(T.size(), 4u);
  EXPECT_NEAR(T[2][2].get<double>(), 1, 1e-3);  // the axis within 2.6 degrees (1 - cos)
  EXPECT_NEAR(T[2][3].get<double>(), 0, 0.05);  // floor: a few times the scan's noise
  EXPECT_TRUE(best["ambiguous"].get<bool>());
  EXPECT_FALSE(best["ambiguity"].get<std::string>().empty());
  EXPECT_FALSE(best["faces"].empty());

  // The same from a saved conversion (its report.json and labels).
  const auto report = dir / "flange.json", labels = dir / "flange.labels";
  r = run("convert " + scan.string() + " -o " + (dir / "flange.step").string() +
              " --no-solid --report " + report.string() + " --labels " + labels.string(),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("search " + report.string() + " --library " + index.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("1. ", 0), 0u) << r.out;
  ASSERT_NE(r.out.find('\n'), std::string::npos) << r.out;
  EXPECT_LT(r.out.find("flange.step"), r.out.find('\n')) << r.out;  // first in the list
}

TEST(RetrieveCli, ErrorsNameTheFileAndTheProblem) {
  test::TempDir dir;
  CliRun r = run("index " + (dir / "nowhere").string() + " -o " + (dir / "i.json").string(), dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "i.json"));

  const auto notes = test::write_file(dir / "notes.json", "{\"mine\": true}");
  std::filesystem::create_directories(dir / "lib");
  r = run("index " + (dir / "lib").string() + " -o " + notes.string(), dir);
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("not a cloud2cad model index"), std::string::npos) << r.err;
  std::ifstream in(notes);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "{\"mine\": true}");  // untouched

  const auto scan = test::write_file(dir / "s.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  r = run("search " + scan.string() + " --library " + notes.string(), dir);
  EXPECT_EQ(r.code, 4);
}

}  // namespace
}  // namespace c2c
