// The HTML report end to end: convert --html and cloud2cad report, opened in a real browser
// (Debian's Chromium through playwright-core, network off) by tests/report/report_browser.mjs,
// which leaves screenshots in the build's test-artifacts folder; and rebuild errors that name
// what is missing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace c2c {
namespace {

// Opens `page` in the browser; returns the checks' result, or fails the test.
nlohmann::json open_in_browser(const std::filesystem::path& page, std::size_t faces,
                               const std::string& shot) {
  std::filesystem::create_directories(C2C_ARTIFACT_DIR);
  const std::string out =
      shell_output(std::string("C2C_WEB_DIR=") + C2C_SOURCE_DIR + "/web node " + C2C_SOURCE_DIR +
                   "/tests/report/report_browser.mjs " + page.string() + " " +
                   std::to_string(faces) + " " + C2C_ARTIFACT_DIR + "/" + shot);
  const auto at = out.find("C2C_RESULT ");
  if (at == std::string::npos || out.find("C2C_FAIL") != std::string::npos) {
    ADD_FAILURE() << "the browser check failed: " << out;
    return {};
  }
  return nlohmann::json::parse(out.substr(at + 11, out.find('\n', at) - at - 11));
}

TEST(ReportCli, HtmlReportWorksInARealBrowser) {
  test::TempDir dir;
  const auto scan = dir / "cb.ply";
  CliRun r =
      run("synth counterbore -o " + scan.string() + " --points 20000 --noise 0.002 --seed 5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto step = dir / "cb.step", report = dir / "cb.json", labels = dir / "cb.labels",
             html = dir / "cb.html";
  r = run("convert " + scan.string() + " -o " + step.string() + " --report " + report.string() +
              " --labels " + labels.string() + " --html " + html.string(),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(std::ifstream(report));
  ASSERT_TRUE(rep["solid"]["closed"].get<bool>());
  EXPECT_EQ(rep["model_faces"].size(), rep["faces"].size());
  EXPECT_EQ(rep["files"]["scan"], std::filesystem::absolute(scan).string());

  const nlohmann::json first = open_in_browser(html, rep["faces"].size(), "report.png");
  ASSERT_FALSE(first.is_null());
  EXPECT_EQ(first["rows"], rep["faces"].size());
  // The face clicked on screen is the one the panel describes, as report.json has it.
  const int clicked = first["clicked"].get<int>();
  ASSERT_LT(clicked, static_cast<int>(rep["faces"].size()));
  EXPECT_NE(
      first["panel"].get<std::string>().find("Face " + std::to_string(clicked) + ": " +
                                             rep["faces"][clicked]["type"].get<std::string>()),
      std::string::npos)
      << first["panel"];
  // A blank or failed canvas shows one or two colours; shaded faces of several kinds many more.
  EXPECT_GT(first["faceColours"].get<int>(), 8);
  EXPECT_LT(first["edgesOnlyColours"].get<int>(), first["faceColours"].get<int>());

  // The same page again from the saved report, labels and scan (paths from report.json).
  const auto rebuilt = dir / "rebuilt.html";
  r = run("report " + report.string() + " --html " + rebuilt.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json second = open_in_browser(rebuilt, rep["faces"].size(), "report-rebuilt.png");
  ASSERT_FALSE(second.is_null());
  EXPECT_EQ(second["clicked"], first["clicked"]);
}

// A B-spline face's parameters are a frame, knot vectors and a grid of poles: the table names the
// grid's size and the knots' count, not hundreds of coordinates.
TEST(ReportCli, HtmlReportSummarisesABSplineFace) {
  test::TempDir dir;
  const auto scan = dir / "panel.ply";
  CliRun r = run("synth panel -o " + scan.string() + " --points 30000 --noise 0.001 --seed 3", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = dir / "panel.json", html = dir / "panel.html";
  r = run("convert " + scan.string() + " -o " + (dir / "panel.step").string() + " --no-solid" +
              " --report " + report.string() + " --html " + html.string(),
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(std::ifstream(report));
  std::size_t spline = rep["faces"].size();
  for (std::size_t f = 0; f < rep["faces"].size(); ++f)
    if (rep["faces"][f]["type"] == "bspline") spline = f;
  ASSERT_LT(spline, rep["faces"].size()) << "the panel's top is a B-spline face";
  const nlohmann::json shown = open_in_browser(html, rep["faces"].size(), "report-bspline.png");
  ASSERT_FALSE(shown.is_null());
  const auto& params = rep["faces"][spline]["params"];
  const std::string text = shown["params"][spline].get<std::string>();
  EXPECT_NE(text.find("poles " + std::to_string(params["poles"].size()) + " \u00d7 " +
                      std::to_string(params["poles"][0].size()) + " grid"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("knots_u " + std::to_string(params["knots_u"].size()) + " values"),
            std::string::npos)
      << text;
  EXPECT_LT(text.size(), 400u) << text;
}

TEST(ReportCli, RebuildNamesWhatIsMissingOrWrong) {
  test::TempDir dir;
  const auto bare = test::write_file(dir / "bare.json", R"({"points": 3, "faces": []})");
  CliRun r = run("report " + bare.string() + " --html " + (dir / "a.html").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("records no scan file"), std::string::npos) << r.err;

  const auto scan = test::write_file(dir / "s.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  const auto labels = test::write_file(dir / "s.labels", "-1\n-1\n");
  r = run("report " + bare.string() + " --scan " + scan.string() + " --labels " + labels.string() +
              " --html " + (dir / "a.html").string(),
          dir);
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("s.labels: 2 labels for the 3 points"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.html"));

  const auto broken = test::write_file(dir / "broken.json", "{\"faces\": [");
  r = run("report " + broken.string() + " --html " + (dir / "b.html").string(), dir);
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("broken.json: not valid JSON"), std::string::npos) << r.err;

  const auto taken = test::write_file(dir / "taken.html", "keep me");
  const auto three = test::write_file(dir / "s3.labels", "-1\n-1\n-1\n");
  r = run("report " + bare.string() + " --scan " + scan.string() + " --labels " + three.string() +
              " --html " + taken.string(),
          dir);
  EXPECT_EQ(r.code, 6);
  std::ifstream in(taken);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "keep me");
}

}  // namespace
}  // namespace c2c
