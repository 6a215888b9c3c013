#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "c2c/eval/assignment.h"
#include "c2c/eval/segmentation_metrics.h"

namespace c2c {
namespace {

double brute_force_best(const Eigen::MatrixXd& c) {
  // Rows <= columns: try every injective map of rows to columns.
  std::vector<int> cols(c.cols());
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double s = 0;
    for (int r = 0; r < c.rows(); ++r) s += c(r, cols[r]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Assignment, MatchesBruteForceOnSmallCases) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + trial % 5, cols = rows + (trial / 5) % 3;
    Eigen::MatrixXd c(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        c(i, j) = trial % 2 ? u(rng) : std::round(3 * u(rng));  // ties too
    const std::vector<int> a = eval::min_cost_assignment(c);
    double s = 0;
    std::vector<int> seen;
    for (int r = 0; r < rows; ++r) {
      ASSERT_GE(a[r], 0);
      seen.push_back(a[r]);
      s += c(r, a[r]);
    }
    std::sort(seen.begin(), seen.end());
    EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
    // Sums of at most 5 costs in [-1, 1]: the two optima differ by rounding only.
    EXPECT_NEAR(s, brute_force_best(c), 1e-12);
    // More rows than columns: the transpose's answer.
    const std::vector<int> t = eval::min_cost_assignment(Eigen::MatrixXd(c.transpose()));
    EXPECT_EQ(std::count(t.begin(), t.end(), -1), cols - rows);
  }
}

eval::Labelled truth_labels(int points, int groups) {
  eval::Labelled t;
  for (int i = 0; i < points; ++i) t.labels.push_back(i % groups);
  for (int g = 0; g < groups; ++g)
    t.surfaces[g] = Plane{Eigen::Vector3d(0, 0, g), Eigen::Vector3d::UnitZ()};
  return t;
}

TEST(SegmentationMetrics, PerfectPredictionScoresOne) {
  const eval::Labelled truth = truth_labels(10000, 8);
  eval::Labelled pred = truth;
  // Renumbered labels are still a perfect segmentation.
  for (int& l : pred.labels) l = 100 + 7 * l;
  pred.surfaces.clear();
  for (const auto& [g, s] : truth.surfaces) pred.surfaces[100 + 7 * g] = s;
  const auto m = eval::evaluate_segmentation(truth, pred, 10.0);
  EXPECT_DOUBLE_EQ(m.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(m.weighted_iou, 1.0);
  EXPECT_DOUBLE_EQ(m.type_accuracy, 1.0);
  EXPECT_DOUBLE_EQ(m.coverage, 1.0);
  EXPECT_DOUBLE_EQ(m.segments_per_group, 1.0);
  EXPECT_EQ(m.matched, 8);
  EXPECT_EQ(m.confusion[0][0], 8);
  EXPECT_EQ(m.position_error, 0.0);
}

TEST(SegmentationMetrics, RandomPredictionScoresLow) {
  const eval::Labelled truth = truth_labels(10000, 8);
  eval::Labelled pred;
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<int> label(0, 7);
  for (int i = 0; i < 10000; ++i) pred.labels.push_back(label(rng));
  for (int g = 0; g < 8; ++g) pred.surfaces[g] = Sphere{Eigen::Vector3d::Zero(), 1.0};
  const auto m = eval::evaluate_segmentation(truth, pred, 10.0);
  // Random labels over 8 equal groups: each matched pair shares 1/64 of the points and unites
  // 2/8 - 1/64 of them, an IoU of 1/15 (0.067).
  EXPECT_LT(m.mean_iou, 0.1);
  EXPECT_EQ(m.type_accuracy, 0.0);
  EXPECT_EQ(m.confusion[0][1], m.matched);
}

TEST(SegmentationMetrics, OverSegmentationUnassignedPointsAndOutliers) {
  eval::Labelled truth = truth_labels(1000, 2);
  truth.labels[0] = -1;  // an outlier: not counted for coverage
  eval::Labelled pred;
  for (int i = 0; i < 1000; ++i) {
    const int g = i % 2;
    // Group 0 split in two segments of 250; a fifth of group 1 (i % 10 == 1) left unassigned.
    pred.labels.push_back(g == 0 ? (i % 4 == 0 ? 10 : 11) : (i % 10 == 1 ? -1 : 20));
  }
  pred.surfaces = {{10, truth.surfaces[0]}, {11, std::nullopt}, {20, truth.surfaces[1]}};
  const auto m = eval::evaluate_segmentation(truth, pred, 1.0);
  EXPECT_EQ(m.groups, 2);
  EXPECT_EQ(m.segments, 3);
  EXPECT_DOUBLE_EQ(m.segments_per_group, 1.5);
  // 999 inliers (point 0 is the outlier), 100 of them unassigned (i % 10 == 1); 1e-12 is rounding.
  EXPECT_NEAR(m.coverage, 899.0 / 999.0, 1e-12);
  // Group 0 (499 inliers) matches segment 11 (250 points, all its own); group 1 keeps 400 of 500.
  EXPECT_NEAR(m.mean_iou, (250.0 / 499.0 + 400.0 / 500.0) / 2, 1e-12);
  EXPECT_EQ(m.confusion[0][0], 1);  // group 1 -> segment 20, a plane
  EXPECT_EQ(m.confusion[0][6], 1);  // group 0 -> segment 11, of unknown kind
  EXPECT_DOUBLE_EQ(m.type_accuracy, 0.5);
  EXPECT_THROW(eval::evaluate_segmentation(truth, eval::Labelled{{1, 2}, {}}, 1.0), std::exception);
}

}  // namespace
}  // namespace c2c
