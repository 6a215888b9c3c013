// Model search: the invariants it compares, the index (contents, incremental updates, round
// trip, links and unreadable files), and search itself on single range images under random
// poses: the right model among same-shape parts of other sizes, and its pose.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>

#include "c2c/core/draws.h"
#include "c2c/core/error.h"
#include "c2c/export/write_shape.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/pipeline/convert.h"
#include "c2c/retrieve/model_index.h"
#include "c2c/retrieve/search.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/virtual_scanner.h"
#include "test_util.h"

namespace c2c::retrieve {
namespace {

using V = Eigen::Vector3d;

TEST(RetrieveFeatures, AnglesAndAnchorDistances) {
  const Plane floor{{0, 0, 0}, {0, 0, 1}}, roof{{3, 1, 5}, {0, 0, -1}}, wall{{4, 0, 0}, {1, 0, 0}};
  const Cylinder up{{1, 0, 7}, {0, 0, 1}, 2}, across{{0, 5, 2}, {1, 0, 0}, 1};
  const Sphere ball{{1, 3, 0}, 1};
  // Exact values of whole-number geometry: the tolerances are rounding (1e-9 for angles, which
  // pass through an arccosine, and for the rotated pair below).
  EXPECT_NEAR(*angle_between(floor, roof), 180, 1e-9);  // outward normals have a sense
  EXPECT_NEAR(*angle_between(floor, wall), 90, 1e-9);
  EXPECT_NEAR(*angle_between(Cylinder{{0, 0, 0}, {0, 0, -1}, 1}, up), 0, 1e-9);  // axes do not
  EXPECT_FALSE(angle_between(ball, floor));
  EXPECT_NEAR(anchor_distance(floor, roof), 5, 1e-12);  // parallel planes
  EXPECT_NEAR(anchor_distance(floor, wall), 0, 1e-12);  // planes that meet
  EXPECT_NEAR(anchor_distance(up, wall), 3, 1e-12);     // axis parallel to a plane
  EXPECT_NEAR(anchor_distance(up, across), 5, 1e-12);   // skew axes
  EXPECT_NEAR(anchor_distance(ball, up), 3, 1e-12);     // centre to axis
  EXPECT_NEAR(anchor_distance(ball, roof), 5, 1e-12);   // centre to plane
  // Radii 0.01 and 0.5 apart against a length tolerance of 0.02.
  EXPECT_TRUE(same_size(up, Cylinder{{9, 9, 9}, {1, 0, 0}, 2.01}, 0.02, 1));
  EXPECT_FALSE(same_size(up, Cylinder{{9, 9, 9}, {1, 0, 0}, 2.5}, 0.02, 1));
  // A pose moves a surface rigidly: invariants survive it.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, V(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = V(10, -4, 2);
  EXPECT_NEAR(anchor_distance(transformed(up, T), transformed(across, T)), 5, 1e-9);
  EXPECT_NEAR(*angle_between(transformed(floor, T), transformed(wall, T)), 90, 1e-9);
}

TEST(RetrieveIndex, DescribesAPartBySurfacesRelationsAndSymmetry) {
  const IndexedModel cb = describe_model(synth::build_model("counterbore"));
  EXPECT_EQ(cb.cad_faces, 9);
  int planes = 0, cylinders = 0;
  for (const Feature& f : cb.features) {
    planes += std::holds_alternative<Plane>(f.surface);
    cylinders += std::holds_alternative<Cylinder>(f.surface);
  }
  EXPECT_EQ(planes, 7);  // six sides and the counterbore's floor
  EXPECT_EQ(cylinders, 2);
  EXPECT_EQ(cb.relations.size(), cb.features.size() * (cb.features.size() - 1) / 2);
  // The two largest are the bottom and the top (with its hole): parallel, opposite, 20 apart.
  const Relation& r = cb.relations[0];
  EXPECT_EQ(r.a, 0);
  EXPECT_EQ(r.b, 1);
  // The model's exact planes (z = 0 and z = 20): rounding only.
  EXPECT_NEAR(r.angle_deg, 180, 1e-6);
  EXPECT_NEAR(r.distance, 20, 1e-6);
  EXPECT_FALSE(r.adjacent);
  EXPECT_FALSE(cb.axisymmetric);
  EXPECT_EQ(cb.samples.size(), 4096u);
  // Samples lie on the exact surface of their feature, with outward normals.
  for (std::size_t i = 0; i < cb.samples.size(); ++i) {
    const int f = cb.sample_feature[i];
    ASSERT_GE(f, 0);
    // Samples are stored as floats: ~2e-6 of rounding per coordinate at ~60 mm; 1e-4 is a margin.
    EXPECT_LT(std::abs(signed_distance(cb.features[f].surface, cb.samples[i].cast<double>())),
              1e-4);
  }
  EXPECT_TRUE(describe_model(synth::build_model("stepped_shaft")).axisymmetric);
  const IndexedModel ball = describe_model(synth::build_model("sphere"));
  EXPECT_TRUE(ball.spherical);
  EXPECT_EQ(ball.features.size(), 1u);  // the two CAD faces of a STEP sphere are one surface
}

TEST(RetrieveIndex, UpdatesIncrementallyFollowsLinksAndKeepsUnreadableFiles) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "lib/sub");
  write_shape(dir / "lib/block.step", synth::build_model("block"));
  write_shape(dir / "lib/sub/washer.brep", synth::build_model("washer"));
  test::write_file(dir / "lib/broken.step", "ISO-10303-21; not really\n");
  test::write_file(dir / "lib/notes.txt", "not a model\n");
  std::filesystem::create_directories(dir / "elsewhere");
  write_shape(dir / "elsewhere/pipe.iges", synth::build_model("pipe"));
  std::filesystem::create_directory_symlink(dir / "elsewhere", dir / "lib/linked");
  std::filesystem::create_directory_symlink(dir / "lib", dir / "lib/sub/loop");  // a cycle

  ModelIndex index;
  IndexUpdate u = update_index(index, dir / "lib");
  EXPECT_EQ(u.added, 4);  // block, washer, pipe (through the link), broken
  EXPECT_EQ(u.failed, 1);
  ASSERT_EQ(index.models.size(), 4u);
  int good = 0;
  for (const IndexedModel& m : index.models) good += m.error.empty() && !m.features.empty();
  EXPECT_EQ(good, 3);

  save_index(index, dir / "index.json");
  ModelIndex back = load_index(dir / "index.json");
  ASSERT_EQ(back.models.size(), index.models.size());
  for (std::size_t i = 0; i < back.models.size(); ++i) {
    EXPECT_EQ(back.models[i].path, index.models[i].path);
    EXPECT_EQ(back.models[i].features.size(), index.models[i].features.size());
    EXPECT_EQ(back.models[i].samples, index.models[i].samples);
    EXPECT_EQ(back.models[i].error, index.models[i].error);
  }

  u = update_index(back, dir / "lib");
  EXPECT_EQ(u.unchanged, 4);
  EXPECT_EQ(u.added + u.updated + u.removed, 0);
  std::filesystem::remove(dir / "lib/sub/washer.brep");
  write_shape(dir / "lib/block.step", synth::build_model("cylinder"));  // same name, new content
  u = update_index(back, dir / "lib");
  EXPECT_EQ(u.removed, 1);
  EXPECT_EQ(u.updated, 1);
  EXPECT_EQ(u.unchanged, 2);
}

TEST(RetrieveIndex, DamagedIndexIsAFormatErrorNamingTheField) {
  ModelIndex index;
  index.models.push_back(describe_model(synth::build_model("counterbore")));
  index.models[0].path = "/lib/counterbore.step";
  test::TempDir dir;
  save_index(index, dir / "index.json");
  const nlohmann::json good = nlohmann::json::parse(std::ifstream(dir / "index.json"));
  ASSERT_GE(good["models"][0]["relations"].size(), 1u);
  const int n = static_cast<int>(good["models"][0]["features"].size());
  EXPECT_EQ(index_from_json(good, "i.json").models[0].features.size(), static_cast<std::size_t>(n));
  struct Case {
    std::function<void(nlohmann::json&)> damage;
    std::string message;
  };
  const std::vector<Case> cases = {
      // Feature indices that search would follow out of the model's features.
      {[n](nlohmann::json& j) { j["models"][0]["relations"][0][1] = n; },
       "i.json.models[0].relations[0][1]"},
      {[](nlohmann::json& j) { j["models"][0]["relations"][0][0] = -1; },
       "i.json.models[0].relations[0][0]: -1"},
      {[](nlohmann::json& j) {
         j["models"][0]["relations"][0][1] = j["models"][0]["relations"][0][0];
       },
       "relates a feature to itself"},
      {[](nlohmann::json& j) { j["models"][0]["features"][0]["faces"][0] = 10000; },
       "features[0].faces[0]: 10000"},
      {[](nlohmann::json& j) { j["models"][0]["samples"] = "AAAA"; },
       "i.json.models[0]: has a malformed surface sample"},
      {[](nlohmann::json& j) { j["models"][0]["features"][0]["params"] = 1; },
       "i.json.models[0].features[0]: bad face"},
      {[](nlohmann::json& j) { j["models"][0]["size"] = -4; }, "i.json.models[0].size: -4"},
      {[](nlohmann::json& j) { j["options"]["sliver_fraction"] = "x"; },
       "i.json.options.sliver_fraction: is not a number"},
      {[](nlohmann::json& j) { j["models"] = {1}; }, "i.json.models[0]: is not an object"},
      // A format that is no string (found by fuzz_index: nlohmann's value() threw past us).
      {[](nlohmann::json& j) {
         j["format"] = {1, 2};
       },
       "i.json: is not a cloud2cad model index"},
  };
  for (const Case& c : cases) {
    nlohmann::json doc = good;
    c.damage(doc);
    try {
      index_from_json(doc, "i.json");
      ADD_FAILURE() << c.message;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kFormat);
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

TEST(RetrieveIndex, RefusesFilesThatAreNotIndexes) {
  test::TempDir dir;
  EXPECT_THROW(load_index(dir / "missing.json"), Error);
  test::write_file(dir / "other.json", R"({"format": "something else"})");
  try {
    load_index(dir / "other.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_NE(std::string(e.what()).find("not a cloud2cad model index"), std::string::npos);
  }
  test::write_file(dir / "old.json",
                   R"({"format": "cloud2cad model index", "version": 0, "models": []})");
  try {
    load_index(dir / "old.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("index the folder again"), std::string::npos) << e.what();
  }
}

// A single range image of `shape` under `truth`, segmented into a query.
Query scan_query(const Shape& shape, const Eigen::Isometry3d& truth, int view, std::uint64_t seed) {
  synth::ScannerOptions so;
  so.range_noise = 0.002;
  so.seed = seed;
  synth::ModelScan scan = synth::scan_model(shape, {synth::turntable_views(3)[view]}, so);
  for (V& p : scan.cloud.positions) p = truth * p;
  for (V& n : scan.cloud.normals) n = truth.linear() * n;
  scan.cloud.sensor_origin = truth * *scan.cloud.sensor_origin;
  ConvertOptions co;
  co.solid = false;
  const ConvertResult r = convert_scan(scan.cloud, co);
  return make_query(scan.cloud.positions, r.normals, r.segmentation.labels, r.label_surfaces(),
                    r.stats.spacing, r.stats.noise, scan.cloud.scanner_position());
}

// The mean distance from each posed sample to the surface truly posed (to the tangent plane of
// the nearest truly posed sample: ADD-S, no error for a pose a symmetry of the part explains),
// as a fraction of the diagonal.
double add_s(const IndexedModel& m, const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  std::vector<V> t;
  for (const auto& s : m.samples) t.push_back(truth * s.cast<double>());
  const KnnIndex tree(t);
  double sum = 0;
  for (const auto& s : m.samples) {
    const V p = est * s.cast<double>();
    const int k = tree.nearest(p, 1)[0].id;
    sum += std::abs((truth.linear() * m.sample_normals[k].cast<double>()).dot(p - t[k]));
  }
  return sum / m.samples.size() / m.diagonal;
}

class SearchFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    for (const auto& [name, scale] :
         std::vector<std::pair<std::string, double>>{{"counterbore", 1},
                                                     {"counterbore", 0.8},
                                                     {"block", 1},
                                                     {"l_bracket", 1},
                                                     {"sphere", 1},
                                                     {"cylinder", 1}})
      write_shape(*dir_ / (name + "@" + std::to_string(scale) + ".step"),
                  scaled_shape(synth::build_model(name), scale));
    index_ = new ModelIndex;
    update_index(*index_, dir_->path());
  }
  static void TearDownTestSuite() {
    delete index_;
    delete dir_;
  }
  static const IndexedModel& model(const std::string& file) {
    for (const auto& m : index_->models)
      if (std::filesystem::path(m.path).filename() == file) return m;
    throw std::runtime_error("no " + file);
  }
  static test::TempDir* dir_;
  static ModelIndex* index_;
};
test::TempDir* SearchFixture::dir_ = nullptr;
ModelIndex* SearchFixture::index_ = nullptr;

Eigen::Isometry3d some_pose(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const std::array<double, 4> q = draws<4>(g, rng);
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = 40 * draw_vector(g, rng);
  return T;
}

TEST_F(SearchFixture, FindsThePartAndItsPoseAmongOtherSizes) {
  for (const auto& [file, scale] :
       {std::pair{"counterbore@1.000000.step", 1.0}, {"counterbore@0.800000.step", 0.8}}) {
    SCOPED_TRACE(file);
    const Eigen::Isometry3d truth = some_pose(static_cast<std::uint64_t>(scale * 10));
    const Query q = scan_query(scaled_shape(synth::build_model("counterbore"), scale), truth, 0, 3);
    const SearchResult r = search(*index_, q);
    ASSERT_FALSE(r.results.empty());
    EXPECT_EQ(std::filesystem::path(r.results[0].path).filename(), file);
    // Regression floors (measured below and above them here), not geometric bounds: for scale,
    // 0.003 of the diagonal is 1.5 sigma of the scan's noise.
    EXPECT_LT(add_s(model(file), r.results[0].pose, truth), 0.003);
    EXPECT_GT(r.results[0].coverage, 0.85);
    ASSERT_GE(r.results.size(), 2u);
    EXPECT_GT(r.results[0].score, r.results[1].score + 0.02) << r.results[1].path;
    EXPECT_FALSE(r.results[0].faces.empty());
  }
}

// A part with a free-form face: a scan's B-spline faces are no query features (search.cpp's
// make_query), so the part is found by its analytic faces, and posed by them, or said
// ambiguous where they do not fix the pose.
TEST(Search, FindsAPartWithAFreeFormFaceByItsOtherFaces) {
  test::TempDir dir;
  for (const char* name : {"panel", "knob", "block", "blade"})
    write_shape(dir / (std::string(name) + ".step"), synth::build_model(name));
  ModelIndex index;
  update_index(index, dir.path());
  const Eigen::Isometry3d truth = some_pose(7);
  const SearchResult r = search(index, scan_query(synth::build_model("panel"), truth, 0, 11));
  ASSERT_FALSE(r.results.empty());
  EXPECT_EQ(std::filesystem::path(r.results[0].path).filename(), "panel.step");
  const IndexedModel* panel = nullptr;
  for (const auto& m : index.models)
    if (std::filesystem::path(m.path).filename() == "panel.step") panel = &m;
  ASSERT_NE(panel, nullptr);
  // One view of the panel shows its top (the B-spline) and two sides: without the top as a
  // feature the sides leave a translation free, and the search must say so rather than claim
  // the pose (measured: ambiguous, ADD-S 0.033 of the diagonal).
  const double error = add_s(*panel, r.results[0].pose, truth);
  if (error > 0.003) {
    EXPECT_TRUE(r.results[0].ambiguous) << "ADD-S " << error;
    EXPECT_NE(r.results[0].ambiguity.find("translation"), std::string::npos)
        << r.results[0].ambiguity;
  }
}

TEST_F(SearchFixture, SaysWhenThePoseIsAmbiguous) {
  const Eigen::Isometry3d truth = some_pose(5);
  const SearchResult ball = search(*index_, scan_query(synth::build_model("sphere"), truth, 1, 4));
  ASSERT_FALSE(ball.results.empty());
  EXPECT_EQ(std::filesystem::path(ball.results[0].path).filename(), "sphere@1.000000.step");
  EXPECT_TRUE(ball.results[0].ambiguous);
  EXPECT_NE(ball.results[0].ambiguity.find("sphere"), std::string::npos)
      << ball.results[0].ambiguity;
  // The centre from thousands of points at sigma 0.17 mm is good to ~0.01 mm; 0.005 of the
  // diagonal (0.43 mm) is a margin over that.
  EXPECT_LT((ball.results[0].pose * model("sphere@1.000000.step").axis_point -
             truth * model("sphere@1.000000.step").axis_point)
                .norm(),
            0.005 * model("sphere@1.000000.step").diagonal);

  const SearchResult l = search(*index_, scan_query(synth::build_model("l_bracket"), truth, 0, 5));
  ASSERT_FALSE(l.results.empty());
  EXPECT_EQ(std::filesystem::path(l.results[0].path).filename(), "l_bracket@1.000000.step");
  // A regression floor, as in FindsThePartAndItsPoseAmongOtherSizes.
  EXPECT_LT(add_s(model("l_bracket@1.000000.step"), l.results[0].pose, truth), 0.003);
}

// Parts that differ in a detail: a cylinder 0.5 mm proud of the top face (about three noise
// sigmas) must be told from the plain block, and a blind hole whose bottom the view does not
// reach cannot be told from a through hole: then the simpler model goes first, flagged.
TEST(Search, TellsDetailsApartByEvidenceAndSaysWhenTheViewCannot) {
  test::TempDir dir;
  for (const std::string name : {"block", "near_tangent", "block_through_hole", "block_blind_hole"})
    write_shape(dir / (name + ".step"), synth::build_model(name));
  ModelIndex index;
  update_index(index, dir.path());
  const auto top = [&](const std::string& name, int view) {
    const SearchResult r =
        search(index, scan_query(synth::build_model(name), some_pose(7), view, 11));
    if (r.results.empty()) throw std::runtime_error("no result for " + name);
    return r.results[0];
  };
  const Match bump = top("near_tangent", 2);  // from the side the bump is seen only on the top face
  EXPECT_EQ(std::filesystem::path(bump.path).filename(), "near_tangent.step") << bump.ambiguity;
  EXPECT_EQ(bump.ambiguity.find("another model"), std::string::npos) << bump.ambiguity;
  const Match plain = top("block", 2);
  EXPECT_EQ(std::filesystem::path(plain.path).filename(), "block.step") << plain.ambiguity;
  // A 16 mm hole seen from 35 degrees: 11 of its 12 mm
  const Match blind = top("block_blind_hole", 0);
  EXPECT_EQ(std::filesystem::path(blind.path).filename(), "block_through_hole.step");
  EXPECT_NE(blind.ambiguity.find("another model explains the view as well: " +
                                 (dir / "block_blind_hole.step").string()),
            std::string::npos)
      << blind.ambiguity;
}

}  // namespace
}  // namespace c2c::retrieve
