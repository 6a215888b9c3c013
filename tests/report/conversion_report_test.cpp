// report.json read back: every field the writer puts in comes back, and a damaged report is a
// format error that names the field.
#include "c2c/report/conversion_report.h"

#include <gtest/gtest.h>

#include <functional>

#include "c2c/core/error.h"

namespace c2c::report {
namespace {

ConversionReport example() {
  ConversionReport r;
  r.points = 1234;
  r.spacing = 0.5;
  r.noise = 0.01;
  r.noise_rule = "1.3 times the local estimate: what the faces showed after 1 pass";
  r.faces.push_back({Plane{{0, 0, 1}, {0, 0, 1}}, 600, 0.01, 0.05, 100.0, false, ""});
  r.faces.push_back({Cylinder{{0, 0, 0}, {0, 0, 1}, 5.0}, 500, 0.02, 0.07, 80.0, false,
                     "the lowest score against the noise (BIC)"});
  r.faces.push_back({std::nullopt, 34, 0, 0, 0, false, ""});
  r.faces.push_back({Plane{{0, 0, -1}, {0, 0, -1}}, 0, 0, 0, 100.0, true, ""});
  r.relations.push_back({"perpendicular", 0, 1, 0.001});
  r.edges.push_back({0, 1, "exact", 31.4});
  r.edges.push_back({1, -1, "approximate", 3.0});
  r.solid = {true,      true,
             1,         785.4,
             471.2,     {0, 0, 5},
             {1, 2, 3}, "ShapeFix_Shape: valid after repair",
             "",        ReadBack{1, 3, true, 785.39},
             2};
  r.timings = {{"normals", 0.25}, {"segmentation", 1.5}};
  r.rescan.push_back({"inferred", 3, {0, 0, -1}, 5.0, 0, "no point saw it"});
  r.files = {"/scans/a.ply", "/out/a.step", "/out/a.labels", "M", "given"};
  r.model_faces = {0, 1, 3, -1};
  return r;
}

TEST(ConversionReport, ReadsBackWhatItWrote) {
  const ConversionReport r = example();
  const ConversionReport back = report_from_json(report_json(r), "r.json");
  // Written again it is the same document: every field came back (timings' order aside, which JSON
  // objects do not keep).
  EXPECT_EQ(report_json(back), report_json(r));
  ASSERT_EQ(back.faces.size(), 4u);
  ASSERT_TRUE(back.faces[1].surface);
  EXPECT_EQ(std::get<Cylinder>(*back.faces[1].surface).radius, 5.0);
  EXPECT_EQ(back.noise_rule, r.noise_rule);
  EXPECT_FALSE(report_json(ConversionReport{}).contains("noise_rule"));  // written only when known
  EXPECT_EQ(back.faces[1].kind_rule, "the lowest score against the noise (BIC)");
  EXPECT_FALSE(report_json(r)["faces"][0].contains("kind_rule"));  // written only when known
  EXPECT_FALSE(back.faces[2].surface);
  EXPECT_TRUE(back.faces[3].inferred);
  EXPECT_EQ(back.edges[1].b, -1);
  EXPECT_EQ(back.files.unit, "M");
  EXPECT_EQ(back.files.unit_source, "given");
  EXPECT_EQ(back.model_faces, r.model_faces);
  EXPECT_EQ(back.timings.size(), 2u);  // "total" is the writer's sum, not a stage
  EXPECT_EQ(back.solid.dropped_bodies, 2);
  EXPECT_FALSE(report_json(ConversionReport{})["solid"].contains("dropped_bodies"));
}

// A scene's object carries the bodies its own solid left out, written only when there were some.
TEST(ConversionReport, ReadsBackAnObjectsDroppedBodies) {
  ConversionReport r = example();
  r.objects.push_back({{0, 1}, 900, {0, 0, 0}, {10, 10, 10}, true, true, 785.4, 471.2, {3}, "", 1});
  const ConversionReport back = report_from_json(report_json(r), "r.json");
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.objects[0].dropped_bodies, 1);
  EXPECT_EQ(report_json(back), report_json(r));
  r.objects[0].dropped_bodies = 0;
  EXPECT_FALSE(report_json(r)["objects"][0]["solid"].contains("dropped_bodies"));
}

std::string error_of(const nlohmann::json& doc) {
  try {
    report_from_json(doc, "r.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "read without an error: " << doc.dump();
  return {};
}

TEST(ConversionReport, DamageIsAFormatErrorNamingTheField) {
  const nlohmann::json good = report_json(example());
  struct Case {
    std::function<void(nlohmann::json&)> damage;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j = nlohmann::json::array(); }, "r.json: is not a cloud2cad report"},
      {[](nlohmann::json& j) { j.erase("faces"); }, "r.json: is not a cloud2cad report"},
      {[](nlohmann::json& j) { j["faces"] = 3; }, "r.json.faces: is not an array"},
      {[](nlohmann::json& j) { j["faces"][1]["params"]["radius"] = -5; },
       "r.json.faces[1]: bad face: radius"},
      {[](nlohmann::json& j) {
         j["faces"][0]["params"]["normal"] = {0, 0, 0};
       },
       "normal is the zero vector"},
      {[](nlohmann::json& j) { j["faces"][2]["id"] = 7; },
       "r.json.faces[2].id: is not the face's place"},
      {[](nlohmann::json& j) { j["faces"][0]["rms"] = "small"; },
       "r.json.faces[0].rms: is not a number"},
      {[](nlohmann::json& j) {
         j["edges"][0]["faces"] = {0, 4};
       },
       "r.json.edges[0].faces[1]: 4 is not in [-1, 3]"},
      {[](nlohmann::json& j) { j["edges"][0]["faces"] = {0}; },
       "r.json.edges[0].faces: is not [face, face]"},
      {[](nlohmann::json& j) {
         j["relations"][0]["faces"] = {-2, 1};
       },
       "r.json.relations[0].faces[0]"},
      {[](nlohmann::json& j) { j["model_faces"][2] = 9; },
       "r.json.model_faces[2]: 9 is not in [-1, 3]"},
      {[](nlohmann::json& j) { j["solid"].erase("valid"); }, "r.json.solid: has no \"valid\""},
      {[](nlohmann::json& j) {
         j["solid"]["centroid"] = {0, 1};
       },
       "r.json.solid.centroid: is not [x, y, z]"},
      {[](nlohmann::json& j) { j["files"]["scan"] = 12; }, "r.json.files.scan: is not a string"},
      {[](nlohmann::json& j) { j["faces"][1]["kind_rule"] = 3; },
       "r.json.faces[1].kind_rule: is not a string"},
      {[](nlohmann::json& j) { j["points"] = -1; }, "r.json.points: -1 is not in"},
      {[](nlohmann::json& j) { j["solid"]["dropped_bodies"] = -1; },
       "r.json.solid.dropped_bodies: -1 is not in"},
      {[](nlohmann::json& j) { j["points"] = 18446744073709551615ull; },
       "r.json.points: 18446744073709551615 is over"},
      {[](nlohmann::json& j) { j["rescan"][0]["face"] = 4; }, "r.json.rescan[0].face"},
  };
  for (const Case& c : cases) {
    nlohmann::json doc = good;
    c.damage(doc);
    const std::string message = error_of(doc);
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
}

TEST(ConversionReport, AnObjectsDroppedBodiesAreACount) {
  ConversionReport r = example();
  r.objects.push_back({{0, 1}, 900, {0, 0, 0}, {10, 10, 10}, true, true, 785.4, 471.2, {3}, "", 1});
  nlohmann::json doc = report_json(r);
  doc["objects"][0]["solid"]["dropped_bodies"] = -1;
  const std::string message = error_of(doc);
  EXPECT_NE(message.find("r.json.objects[0].solid.dropped_bodies: -1 is not in"), std::string::npos)
      << message;
}

TEST(ConversionReport, OnlyTheFacesAreRequired) {
  const ConversionReport r =
      report_from_json(nlohmann::json::parse(R"({"faces": [{"type": "unknown"}]})"), "r.json");
  ASSERT_EQ(r.faces.size(), 1u);
  EXPECT_FALSE(r.faces[0].surface);
  EXPECT_EQ(r.files.unit, "MM");
  EXPECT_THROW(read_report("/no/such/report.json"), Error);
}

}  // namespace
}  // namespace c2c::report
