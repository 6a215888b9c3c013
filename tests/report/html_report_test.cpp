// The HTML page: self-contained (the viewer inlined, no address to fetch), the report embedded
// unchanged even when it holds "</script>", the points and mesh recoverable from the page
// exactly as given (relative to the page's origin), edges sorted by kind, big scans subsampled.
#include "c2c/report/html_report.h"

#include <gtest/gtest.h>

#include <cstring>
#include <regex>

#include "c2c/core/base64.h"
#include "c2c/core/error.h"

namespace c2c::report {
namespace {

template <class T>
std::vector<T> decode(const nlohmann::json& j) {
  const auto v = values_of_base64<T>(j.get<std::string>());
  EXPECT_TRUE(v.has_value());
  return v.value_or(std::vector<T>{});
}

nlohmann::json embedded(const std::string& page, const std::string& id) {
  const std::string open = "<script id=\"" + id + "\" type=\"application/json\">";
  const auto at = page.find(open);
  EXPECT_NE(at, std::string::npos) << id;
  const auto end = page.find("</script>", at);
  return nlohmann::json::parse(page.substr(at + open.size(), end - at - open.size()));
}

struct Fixture {
  std::vector<Eigen::Vector3d> positions;
  std::vector<int> labels;
  std::vector<double> residuals;
  ShapeMesh mesh;
  std::vector<int> model_faces{4, 7};  // mesh face 0 is report face 4, mesh face 1 report face 7
  nlohmann::json report;

  Fixture() {
    for (int i = 0; i < 1000; ++i) {
      positions.push_back({1000.0 + i, 2000.0 - i, 0.25 * i});
      labels.push_back(i % 3 - 1);
      residuals.push_back(0.001 * i);
    }
    mesh.vertices = {{1000, 2000, 0}, {1010, 2000, 0}, {1000, 2010, 0}, {1000, 2000, 10}};
    mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    mesh.triangle_face = {0, 1};
    mesh.faces = 2;
    mesh.edges = {{0, 1, {{1000, 2000, 0}, {1000, 2010, 0}}},  // between faces 4 and 7
                  {0, -1, {{1000, 2000, 0}, {1010, 2000, 0}, {1005, 2005, 0}}},  // free boundary
                  {1, 0, {{1000, 2010, 0}, {1000, 2000, 10}}}};  // listed as tangent below
    report = {{"points", 1000},
              {"faces", nlohmann::json::array()},
              {"edges", {{{"faces", {7, 4}}, {"kind", "tangent"}}}},
              {"solid", {{"closed", false}, {"note", "a note with </script><!-- in it"}}}};
  }
  HtmlScene scene() const {
    return {"part.ply", "MM", positions, labels, residuals, &mesh, model_faces, {}};
  }
};

TEST(HtmlReport, IsSelfContainedAndEmbedsTheReportUnchanged) {
  const Fixture f;
  const std::string page = html_report(f.report, f.scene());
  EXPECT_EQ(page.find("<!--C2C-DATA-->"), std::string::npos);
  EXPECT_EQ(page.find("<!--C2C-VIEWER-->"), std::string::npos);
  EXPECT_NE(page.find("Copyright 2010-2026 Three.js Authors"), std::string::npos)
      << "three.js and its licence inlined";
  // Nothing to fetch: no external script, stylesheet or URL the browser would load.
  EXPECT_FALSE(std::regex_search(
      page,
      std::regex(
          R"(<script[^>]*\ssrc=|<link[^>]*href=|https?://[a-z0-9.-]+/[^\s"']*\.(js|css|json))")));
  EXPECT_EQ(embedded(page, "c2c-report"), f.report);
}

TEST(HtmlReport, PointsAndMeshComeBackAsGiven) {
  const Fixture f;
  const nlohmann::json scene = embedded(html_report(f.report, f.scene()), "c2c-scene");
  const Eigen::Vector3d origin(scene["origin"][0], scene["origin"][1], scene["origin"][2]);
  EXPECT_EQ(scene["total_points"], 1000);
  const auto pos = decode<float>(scene["points"]["positions"]);
  const auto labels = decode<std::int32_t>(scene["points"]["labels"]);
  const auto res = decode<float>(scene["points"]["residuals"]);
  ASSERT_EQ(pos.size(), 3000u);
  for (int i = 0; i < 1000; ++i) {
    // About the middle (1499.5, 1505.5, 124.875) the coordinates are multiples of 1/8 under 500:
    // exact in float32. 1e-4 is also above float32's half step at 500 (1.5e-5).
    EXPECT_NEAR(pos[3 * i] + origin.x(), f.positions[i].x(), 1e-4);
    EXPECT_NEAR(pos[3 * i + 2] + origin.z(), f.positions[i].z(), 1e-4);
    EXPECT_EQ(labels[i], f.labels[i]);
    EXPECT_FLOAT_EQ(res[i], static_cast<float>(f.residuals[i]));
  }
  EXPECT_EQ(decode<std::uint32_t>(scene["mesh"]["indices"]),
            (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  // Vertex 3 is only in mesh face 1 (report face 7); vertices 0 and 2 last in face 1 too.
  EXPECT_EQ(decode<std::int32_t>(scene["mesh"]["vertex_face"]),
            (std::vector<std::int32_t>{7, 4, 7, 7}));
  // Edges by kind, as segments (2 points each): the 4-7 edge the report calls tangent (both
  // orders), the free boundary approximate (2 segments).
  EXPECT_EQ(decode<float>(scene["edges"]["tangent"]).size(), 2u * 2 * 3);
  EXPECT_EQ(decode<float>(scene["edges"]["approximate"]).size(), 2u * 2 * 3);
  EXPECT_TRUE(decode<float>(scene["edges"]["exact"]).empty());
}

TEST(HtmlReport, SubsamplesLargeScansEvenly) {
  const Fixture f;
  HtmlOptions opt;
  opt.max_points = 100;
  const nlohmann::json scene = embedded(html_report(f.report, f.scene(), opt), "c2c-scene");
  EXPECT_EQ(scene["total_points"], 1000);
  const auto labels = decode<std::int32_t>(scene["points"]["labels"]);
  const auto pos = decode<float>(scene["points"]["positions"]);
  ASSERT_EQ(labels.size(), 100u);
  const double x0 = scene["origin"][0];
  // Exact in float32, as above: 1e-3 is a margin.
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(pos[3 * k] + x0, 1000.0 + 10 * k, 1e-3);  // every tenth
}

TEST(HtmlReport, RefusesLabelsThatDoNotMatchThePoints) {
  Fixture f;
  f.labels.pop_back();
  EXPECT_THROW(html_report(f.report, f.scene()), Error);
}

}  // namespace
}  // namespace c2c::report
