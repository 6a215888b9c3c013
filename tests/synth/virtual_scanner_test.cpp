#include "c2c/synth/virtual_scanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "c2c/synth/model_library.h"

namespace c2c {
namespace {

TEST(VirtualScanner, FirstHitsOnExactSurfacesFacingTheScanner) {
  const Shape model = synth::build_model("counterbore");
  const auto views = synth::turntable_views(1);
  const synth::ModelScan scan = synth::scan_model(model, views, {.width = 120, .height = 100});
  const PointCloud& c = scan.cloud;
  ASSERT_TRUE(c.grid);
  EXPECT_EQ(c.grid->width, 120);
  EXPECT_EQ(c.grid->height, 100);
  c.check_consistent();
  ASSERT_TRUE(c.sensor_origin);
  // The block's silhouette from this view covers ~42% of a field of view that just holds its
  // bounding sphere: ~5,000 of the 12,000 rays hit; 2,000 is a floor well under that.
  EXPECT_GT(c.size(), 2000u);
  std::set<int> seen_faces;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const int f = scan.truth.face[i];
    ASSERT_GE(f, 0);
    seen_faces.insert(f);
    // The ray caster's tolerance is 1e-9 of the diagonal (7.5e-8 here): 1e-7 is just above it.
    EXPECT_LT(std::abs(signed_distance(*scan.truth.faces[f].surface, c.positions[i])), 1e-7);
    // Facing the scanner, and not grazing (80 degrees at most).
    const Eigen::Vector3d to_eye = (*c.sensor_origin - c.positions[i]).normalized();
    EXPECT_GT(c.normals[i].dot(to_eye), std::cos(80.0 * M_PI / 180) - 1e-9);
  }
  // From above at 35 degrees the top, two sides and the counterbore are seen, the bottom is not.
  int bottom = -1;
  for (const auto& f : scan.truth.faces)
    if (const auto* p = std::get_if<Plane>(&*f.surface); p && p->normal.z() < -0.99) bottom = f.id;
  EXPECT_EQ(seen_faces.count(bottom), 0u);
  // Top, two sides, and the counterbore's wall and floor: at least 5 (the hole below may not show).
  EXPECT_GE(seen_faces.size(), 5u);
}

TEST(VirtualScanner, ViewsMergeAndRangeNoiseIsAlongTheRay) {
  const Shape model = synth::build_model("sphere");
  const synth::ModelScan one =
      synth::scan_model(model, synth::turntable_views(1), {.width = 64, .height = 64});
  const synth::ModelScan three =
      synth::scan_model(model, synth::turntable_views(3), {.width = 64, .height = 64});
  EXPECT_FALSE(three.cloud.grid);  // merged views have no single grid
  // A sphere looks the same from every turntable view: only pixel aliasing differs.
  EXPECT_NEAR(double(three.cloud.size()), 3.0 * one.cloud.size(), 0.01 * one.cloud.size());
  const synth::ModelScan noisy = synth::scan_model(
      model, synth::turntable_views(1), {.width = 64, .height = 64, .range_noise = 0.001});
  double sum = 0;
  for (const auto& p : noisy.cloud.positions) sum += std::abs(p.norm() - 25);
  // Noise along the ray: E|N(0, sigma)| = 0.8 sigma, times the cosine between the ray and the
  // sphere's normal (2/3 on average over a visible hemisphere): about 0.53 sigma of radial error.
  EXPECT_GT(sum / noisy.cloud.size(), 0.2 * 0.001 * noisy.truth.diagonal);
  EXPECT_LT(sum / noisy.cloud.size(), 1.0 * 0.001 * noisy.truth.diagonal);
}

// The block (60 x 40 x 20, from the origin) on a table, one view of 160 x 160 rays.
synth::ModelScan block_scan(synth::ScannerOptions o) {
  o.width = o.height = 160;
  o.table = true;
  return synth::scan_model(synth::build_model("block"), synth::turntable_views(1), o);
}

const Eigen::Vector3d kBlockCentre(30, 20, 10);

TEST(VirtualScanner, TheTableIsOneMoreFaceUnderTheModel) {
  const synth::ModelScan s = block_scan({});
  ASSERT_EQ(s.truth.support, int(s.truth.faces.size()) - 1);
  const auto* top = std::get_if<Plane>(&*s.truth.faces[s.truth.support].surface);
  ASSERT_NE(top, nullptr);
  EXPECT_NEAR(top->normal.z(), 1, 1e-12);
  EXPECT_NEAR(top->point.z(), 0, 1e-9);
  // A group of its own: no face of the part lies on it.
  EXPECT_EQ(std::count_if(
                s.truth.faces.begin(), s.truth.faces.end(),
                [&](const FaceInfo& f) { return f.group == s.truth.faces[s.truth.support].group; }),
            1);
  std::size_t on_table = 0;
  std::set<int> seen;
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    seen.insert(s.truth.face[i]);
    if (s.truth.face[i] == s.truth.support) {
      ++on_table;
      EXPECT_NEAR(s.cloud.positions[i].z(), 0, 1e-9);
    }
  }
  // The table fills most of the view around the block (two diagonals square against a view of
  // one diagonal): over a third of the returns; the block's top and two sides are seen too.
  EXPECT_GT(on_table, s.cloud.size() / 3);
  EXPECT_GE(seen.size(), 4u);
  // From below, the table hides the part: nothing is seen through it.
  const synth::ModelScan below =
      synth::scan_model(synth::build_model("block"), {{Eigen::Vector3d(0.2, 0.1, -1), false}},
                        {.width = 64, .height = 64, .table = true});
  ASSERT_GT(below.cloud.size(), 1000u);
  for (int f : below.truth.face) EXPECT_EQ(f, below.truth.support);
  // The diagonal stays the model's, as every relative tolerance is of the model.
  EXPECT_NEAR(s.truth.diagonal, std::sqrt(60.0 * 60 + 40 * 40 + 20 * 20), 1e-6);
}

// Depth along the optical axis of the single view.
double depth(const synth::ModelScan& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d eye = *s.cloud.sensor_origin;
  return (p - eye).dot((kBlockCentre - eye).normalized());
}

TEST(DepthCamera, NoiseGrowsWithDepthSquared) {
  const double sigma = 0.004;
  const synth::ModelScan s = block_scan({.range_noise = sigma,
                                         .sensor = synth::SensorModel::kDepthCamera,
                                         .warp = 0,
                                         .mixed_pixels = 0,
                                         .correlated = 0});
  const Eigen::Vector3d eye = *s.cloud.sensor_origin;
  // Per table point: the depth error, against where its ray meets the table.
  std::vector<std::pair<double, double>> table;  // (true depth, error)
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    if (s.truth.face[i] != s.truth.support) continue;
    const Eigen::Vector3d ray = (s.cloud.positions[i] - eye).normalized();
    const Eigen::Vector3d exact = eye + ray * (-eye.z() / ray.z());
    const double z = depth(s, exact);
    table.push_back({z, depth(s, s.cloud.positions[i]) - z});
  }
  std::sort(table.begin(), table.end());
  const std::size_t third = table.size() / 3;
  auto rms_and_depth = [&](std::size_t from) {
    double e2 = 0, z = 0;
    for (std::size_t k = from; k < from + third; ++k) {
      e2 += table[k].second * table[k].second;
      z += table[k].first;
    }
    return std::pair{std::sqrt(e2 / third), z / third};
  };
  const auto [near_rms, near_z] = rms_and_depth(0);
  const auto [far_rms, far_z] = rms_and_depth(table.size() - third);
  // Noise sigma (z / z0)^2 and quantisation steps of 2 sigma (z / z0)^2 (uniform error, variance
  // a third of sigma^2): sigma sqrt(4/3) at the centre's depth.
  const double z0 = (kBlockCentre - eye).norm();
  const double mid = sigma * s.truth.diagonal * std::sqrt(4.0 / 3);
  EXPECT_NEAR(near_rms, mid * std::pow(near_z / z0, 2), 0.1 * near_rms);
  EXPECT_NEAR(far_rms, mid * std::pow(far_z / z0, 2), 0.1 * far_rms);
  // The depth range is wide enough for the law to show: far over near noise above 1.5.
  EXPECT_GT(far_rms / near_rms, 1.5);
}

TEST(DepthCamera, DisparitiesAreQuantised) {
  const double sigma = 0.004;
  const synth::ModelScan s =
      block_scan({.range_noise = sigma, .sensor = synth::SensorModel::kDepthCamera});
  const double z0 = (kBlockCentre - *s.cloud.sensor_origin).norm();
  const double q0 = 2 * sigma * s.truth.diagonal;  // the step at the centre's depth
  std::set<long> steps;
  for (const Eigen::Vector3d& p : s.cloud.positions) {
    const double u = z0 * z0 / (q0 * depth(s, p));  // disparity in steps
    EXPECT_NEAR(u, std::round(u), 1e-6 * u);
    steps.insert(std::lround(u));
  }
  // A terrace per step over the view's depth range: tens of them, not a handful.
  EXPECT_GT(steps.size(), 30u);
}

TEST(DepthCamera, MixedPixelsAtDepthJumpsAndDropOutsAtGrazingAngles) {
  const synth::ModelScan ideal = block_scan({});
  const synth::ModelScan cam = block_scan({.sensor = synth::SensorModel::kDepthCamera});
  const synth::ModelScan unmixed =
      block_scan({.sensor = synth::SensorModel::kDepthCamera, .mixed_pixels = 0});
  std::size_t mixed = 0;
  for (std::size_t i = 0; i < cam.cloud.size(); ++i) {
    if (cam.truth.face[i] != -1) continue;
    ++mixed;
    EXPECT_EQ(cam.truth.group[i], -1);
    // Between the block's silhouette and the table behind it: above the table.
    EXPECT_GT(cam.cloud.positions[i].z(), 1e-6);
  }
  // The block's silhouette against the table is some 150 pixels long; half of them mix.
  EXPECT_GT(mixed, 30u);
  EXPECT_LT(mixed, cam.cloud.size() / 20);
  for (int f : unmixed.truth.face) EXPECT_NE(f, -1);
  // Returns past 65 degrees of incidence, of the ideal scanner's: the camera loses most of them.
  auto oblique = [](const synth::ModelScan& s) {
    const Eigen::Vector3d eye = *s.cloud.sensor_origin;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.cloud.size(); ++i)
      if (s.truth.face[i] >= 0 &&
          s.cloud.normals[i].dot((eye - s.cloud.positions[i]).normalized()) <
              std::cos(65 * M_PI / 180))
        ++n;
    return n;
  };
  ASSERT_GT(oblique(ideal), 100u);
  // Drop-outs rise linearly from none at 60 degrees to all at 80: returns spread evenly over 65-80
  // degrees would keep 3/8; more of them lie near 65 here (0.44 kept, measured). Under a half,
  // and over a quarter (the cut is not total).
  const double kept = double(oblique(unmixed)) / double(oblique(ideal));
  EXPECT_LT(kept, 0.5);
  EXPECT_GT(kept, 0.25);
}

TEST(DepthCamera, TheSameSeedGivesTheSameScan) {
  const synth::ScannerOptions o{.range_noise = 0.003, .sensor = synth::SensorModel::kDepthCamera};
  const synth::ModelScan a = block_scan(o), b = block_scan(o);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i)
    ASSERT_EQ(a.cloud.positions[i], b.cloud.positions[i]);
  synth::ScannerOptions other = o;
  other.seed = 2;
  EXPECT_NE(block_scan(other).cloud.positions, a.cloud.positions);
}

}  // namespace
}  // namespace c2c
