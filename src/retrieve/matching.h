// Internal to retrieve: the pieces of search() (search.h) between the query and the ranking.
// Pose hypotheses come from matching the scan's surfaces to a model's (hypotheses.cpp); each is
// verified on the scan's points, refined by ICP and the best kept (verify.cpp).
#pragma once
#include <Eigen/Geometry>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "c2c/neigh/knn_index.h"
#include "c2c/retrieve/search.h"

namespace c2c::retrieve::detail {

constexpr double kDeg = 180 / std::numbers::pi;
using V = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;

// A model prepared for one query: its sample as a k-d tree, the tolerances at its scale.
// (Not movable in effect: the k-d tree refers to `samples`. Filled in place by prepare().)
struct Prepared {
  const IndexedModel* model = nullptr;
  std::vector<V> samples, normals;
  std::unique_ptr<KnnIndex> tree;
  V centroid = V::Zero();
  double size_tol = 0, distance_tol = 0, inlier = 0, sample_spacing = 0;
  int features = 0;  // the largest ones used
};

struct Hypothesis {
  Pose pose = Pose::Identity();
  double cheap = 0;  // weight share of scan features the pose explains
  int free_directions = 0;
  std::vector<std::pair<int, int>> pairs;  // (scan feature, model feature)
  double score = 0, coverage = 0, model_coverage = 0, rms = 0;
  std::vector<float> distances;  // of every verifying point to the model, capped at Context::cap
};

struct Context {
  const Query& q;
  const SearchOptions& opt;
  std::vector<int> scan_features;  // indices into q.features, largest first
  double scan_weight = 0;
  std::vector<int> subsample, coarse;  // scan points that verify (fine, coarse)
  V scan_centroid = V::Zero();
  // With a known sensor: the fine subsample's rays (unit directions from the sensor) to tell
  // which model surface the scanner should have seen.
  std::vector<V> ray_dirs;
  std::unique_ptr<KnnIndex> rays;  // over ray_dirs
  double ray_spacing = 0;          // typical angle between neighbouring rays (radians)
  // Where a verifying point's distance stops counting: the same for every model, so that two
  // models' distances compare point by point.
  double cap = 0;
};

// A model's best pose, with the distances of the verifying points to it.
struct Candidate {
  Match match;
  std::vector<float> distances;
};

// Same kind and size, and no more of it seen than the model has (planes: the area the points
// covered, with slack for noise and the cells along its outline).
bool compatible(const Feature& scan, const Feature& model, const Prepared& pm, double angle_tol);

// Pose hypotheses for one model: pairs of non-parallel scan directions matched to model pairs
// with the same angle and anchor distance; failing those, one direction (rotation about it
// sampled every 10 degrees); failing that (spheres only), the identity rotation.
std::vector<Hypothesis> hypotheses(const Context& c, const Prepared& pm);

// The model and its tolerances at its scale: all the prefilter needs.
void set_tolerances(Prepared& p, const IndexedModel& m, const Query& q, const SearchOptions& opt);

// ... and its surface sample as a k-d tree, for hypotheses and verification.
void prepare(Prepared& p, const IndexedModel& m, const Query& q, const SearchOptions& opt);

// Cheap invariants: the share of the scan's surface weight some model surface of that kind and
// size explains, times how many of the scan's pairwise angles and distances the model has.
double prefilter(const Context& c, const Prepared& pm, double scan_extent);

// A model's best pose, with the distances of the verifying points to it.
Candidate best_match(const Context& c, const Prepared& pm);

}  // namespace c2c::retrieve::detail
