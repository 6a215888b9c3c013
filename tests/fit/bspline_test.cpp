// B-spline faces: the fit of scattered points recovers a free-form sheet to within the noise, the
// report's params round-trip, and malformed params are refused.
#include "c2c/fit/bspline.h"

#include <gtest/gtest.h>

#include "c2c/core/error.h"
#include "c2c/eval/param_error.h"
#include "c2c/fit/surface_json.h"
#include "c2c/synth/sample_surface.h"

namespace c2c {
namespace {

// Sheets of side 100 with one to two and a half swells across, 20,000 points, noise 0.2% of the
// side: the fit's rms is the noise's (within 10%), and the fitted surface stays within three
// sigmas of the true one everywhere over it (an 11 x 11 grid).
TEST(BSplineFit, RecoversRandomSheetsToTheNoise) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const Surface truth = synth::random_surface(SurfaceKind::kBSpline, 50, rng);
    const double sigma = 0.2;
    const synth::Sample s = synth::sample_surface(truth, 1.0, 20000, sigma, rng);
    const auto fit = fit_bspline(s.points, {.noise = sigma});
    ASSERT_TRUE(fit) << trial;
    EXPECT_EQ(kind_of(fit->surface), SurfaceKind::kBSpline);
    EXPECT_LT(fit->rms, 1.1 * sigma) << trial;
    EXPECT_GT(fit->rms, 0.9 * sigma) << trial;
    const eval::ParamError e = eval::compare_surfaces(fit->surface, truth, 1.0);
    EXPECT_TRUE(e.same_kind);
    EXPECT_LT(e.position, 3 * sigma) << trial;
  }
}

// The fit gives its residual and the caller judges: on a closed tube, which is no height field
// over any plane, it is far above the noise; under 50 points there is no fit.
TEST(BSplineFit, ATubeIsFarFromAnyHeightField) {
  std::mt19937_64 rng(2);
  const Cylinder c{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 10};
  const synth::Sample tube = synth::sample_surface(c, 1.0, 5000, 0.01, rng);
  const auto fit = fit_bspline(tube.points, {.noise = 0.01});
  ASSERT_TRUE(fit);
  EXPECT_GT(fit->rms, 100 * 0.01);
  const std::vector<Eigen::Vector3d> few(tube.points.begin(), tube.points.begin() + 40);
  EXPECT_FALSE(fit_bspline(few, {.noise = 0.01}));
}

// The extension past the points is smooth: beyond a plane's points a fitted plane stays a plane.
TEST(BSplineFit, ExtendsPastThePointsSmoothly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-20, 20);
  std::normal_distribution<double> g(0, 0.02);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 4000; ++i) {
    const double x = u(rng), y = u(rng);
    pts.emplace_back(x, y, 0.01 * x * x + g(rng));  // a gentle parabolic trough
  }
  const auto fit = fit_bspline(pts, {.noise = 0.02});
  ASSERT_TRUE(fit);
  const auto& b = std::get<BSpline>(fit->surface);
  // The domain reaches 10% of the extent (about 4) past the points on every side.
  EXPECT_LT(b.knots_u(0), -23);
  EXPECT_GT(b.knots_u(b.knots_u.size() - 1), 23);
  // The penalty on second differences continues the surface along its slope at the border: 3
  // past the points it is within 0.2 of the trough, which bends 0.09 away from a straight
  // continuation there, on either side.
  EXPECT_LT(std::abs(signed_distance(fit->surface, Eigen::Vector3d(23, 0, 5.29))), 0.2);
  EXPECT_LT(std::abs(signed_distance(fit->surface, Eigen::Vector3d(-23, 5, 5.29))), 0.2);
}

TEST(BSplineJson, ParamsRoundTrip) {
  std::mt19937_64 rng(4);
  const Surface s = synth::random_surface(SurfaceKind::kBSpline, 10, rng);
  nlohmann::json face = {{"type", "bspline"}, {"params", surface_params_json(s)}};
  EXPECT_EQ(face["params"]["degrees"], (nlohmann::json{3, 3}));
  EXPECT_EQ(face["params"]["poles"].size(), 7u);
  const auto back = surface_from_json(face, "face 0");
  ASSERT_TRUE(back);
  const synth::Sample on = synth::sample_surface(s, 1.0, 100, 0.5, rng);
  for (const auto& p : on.points)
    EXPECT_NEAR(signed_distance(*back, p), signed_distance(s, p), 1e-9);
  // Ground truth may give the kind alone.
  EXPECT_FALSE(surface_from_json({{"type", "bspline"}}, "truth face 3"));
}

TEST(BSplineJson, MalformedParamsAreRefusedWithTheirPlace) {
  std::mt19937_64 rng(4);
  const Surface s = synth::random_surface(SurfaceKind::kBSpline, 10, rng);
  const nlohmann::json good = {{"type", "bspline"}, {"params", surface_params_json(s)}};
  auto refused = [](const nlohmann::json& face, const std::string& says) {
    try {
      surface_from_json(face, "report.json face 7");
      ADD_FAILURE() << "accepted: " << says;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kFormat);
      EXPECT_NE(std::string(e.what()).find("report.json face 7"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  nlohmann::json f = good;
  f["params"]["poles"][2][3][0] = f["params"]["poles"][2][3][0].get<double>() + 1;
  refused(f, "not a height field");
  f = good;
  f["params"]["knots_u"].erase(0);
  refused(f, "knots_u");
  f = good;
  f["params"]["knots_u"][4] = f["params"]["knots_u"][0];  // an end knot 5 times: an empty span
  refused(f, "repeats an end knot");
  f = good;
  std::swap(f["params"]["knots_v"][4], f["params"]["knots_v"][5]);
  refused(f, "not ascending");
  f = good;
  f["params"]["degrees"] = {2, 3};
  refused(f, "degrees");
  f = good;
  f["params"]["poles"][1].erase(0);
  refused(f, "not a grid");
}

}  // namespace
}  // namespace c2c
