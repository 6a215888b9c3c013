// Every scan in ../shared/data (real sensors, and the CAD meshes and samples from elsewhere) and
// the bundled example converts end to end as a user would run it: exit 0, a STEP file that reads
// back, and a report whose solid (a scene's: one per object) is what the STEP holds.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "c2c/brep/shape.h"
#include "cli/cli_run.h"
#include "test_util.h"

namespace c2c {
namespace {

std::vector<std::filesystem::path> scans() {
  std::vector<std::filesystem::path> out{std::filesystem::path(C2C_SOURCE_DIR) /
                                         "examples/boxes_kinect.ply"};
  const std::filesystem::path shared = test::shared_data();
  if (!std::filesystem::exists(shared)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(
           shared, std::filesystem::directory_options::skip_permission_denied)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() &&
        (ext == ".pcd" || ext == ".ply" || ext == ".xyz" || ext == ".xyzc" || ext == ".stl"))
      out.push_back(e.path());
  }
  std::sort(out.begin() + 1, out.end());
  return out;
}

std::string test_name(const std::filesystem::path& p) {
  std::string s = p.parent_path().filename().string() + "_" + p.stem().string() + "_" +
                  p.extension().string().substr(1);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

class RealScanConverts : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(RealScanConverts, ToAStepFileThatReadsBackAsTheReportSays) {
  const std::filesystem::path scan = GetParam();
  test::TempDir dir;
  const auto step = dir / "out.step", report = dir / "out.json", labels = dir / "out.labels",
             objects = dir / "out.objects";
  // --skip-bad-lines: the gym ball's last line is cut off upstream (reported, then skipped).
  const CliRun r = run("convert " + scan.string() + " -o " + step.string() + " --report " +
                           report.string() + " --labels " + labels.string() + " --object-labels " +
                           objects.string() + " --skip-bad-lines --quiet",
                       dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(std::ifstream(report));
  EXPECT_FALSE(rep["faces"].empty());
  // The real sensors' scans (and the bundled Kinect scene) are in metres, which no file says.
  if (scan.string().find("/real/") != std::string::npos || scan.stem() == "boxes_kinect") {
    EXPECT_EQ(rep["files"]["unit"], "M") << rep["files"]["unit_source"];
  }
  // Read back in the scan's unit, the report's.
  const ShapeSummary s = read_cad(step, rep["files"]["unit"].get<std::string>()).summary();
  EXPECT_GT(s.faces, 0);
  // The solids the report describes: a scene's closed objects, or one.
  int solids = 0;
  double volume = 0;
  if (rep.contains("objects")) {
    for (const auto& o : rep["objects"])
      if (o["solid"]["closed"].get<bool>() && o["solid"]["valid"].get<bool>()) {
        ++solids;
        volume += o["solid"]["volume"].get<double>();
      }
  } else if (rep["solid"]["closed"].get<bool>() && rep["solid"]["valid"].get<bool>()) {
    solids = 1;
    volume = rep["solid"]["volume"].get<double>();
  }
  // As many solids in the file as the report counts (none for open faces) and describes.
  EXPECT_EQ(s.solids, rep["solid"]["solids"].get<int>()) << rep["solid"].dump();
  EXPECT_EQ(s.solids, solids) << "the report's closed valid solids";
  if (solids > 0) {
    EXPECT_TRUE(s.valid);
    // The report's volume is the written shape's: 1e-6 relative covers the reals as STEP prints
    // them, and the shape's area times its tolerance the most its faces may move where the reader
    // rebuilds its edges' curves on them within that tolerance (an upper bound: the mug scene's
    // solid is 9e-6 apart, the bound 9e-4; the other scans' shapes are exact to 1e-7 m or mm).
    EXPECT_NEAR(s.volume, volume, 1e-6 * std::abs(s.volume) + s.area * s.tolerance);
  }
  // One label per point read (missing returns have none); one object label per point, or per
  // pixel of a range image (missing returns included).
  const CliRun info = run("info --json --skip-bad-lines --quiet " + scan.string(), dir);
  ASSERT_EQ(info.code, 0) << info.err;
  const auto about = nlohmann::json::parse(info.out);
  auto lines = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) n += !line.empty();
    return n;
  };
  EXPECT_EQ(lines(labels), about["points"].get<std::size_t>());
  EXPECT_EQ(lines(objects), about.contains("grid") ? about["grid"]["width"].get<std::size_t>() *
                                                         about["grid"]["height"].get<std::size_t>()
                                                   : about["points"].get<std::size_t>());
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealScanConverts, ::testing::ValuesIn(scans()),
                         [](const auto& info) { return test_name(info.param); });

}  // namespace
}  // namespace c2c
