// Model search: which indexed CAD model a scan shows, and where it sits. Candidate models by
// cheap invariants (kinds and sizes of the largest scan surfaces, their pairwise angles and
// distances); pose hypotheses from minimal sets of surface correspondences (two non-parallel
// directions, or one axis, plus the anchors that fix the position); each verified by the
// distance of the scan points to the posed model's surface sample and by how much of the
// surfaces it touches the scan covers; the best refined by point-to-plane ICP; models ranked by
// verified coverage and residual.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "c2c/retrieve/model_index.h"

namespace c2c::retrieve {

struct Query {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;   // oriented out of the material; may be empty
  std::vector<Feature> features;          // largest first; weight = points
  std::optional<Eigen::Vector3d> sensor;  // where the scanner stood, when known
  double spacing = 0, noise = 0;
};

// One feature per segmentation face with a surface and at least `min_points` points; plane
// normals turned to the side the points' normals (else the sensor) face.
Query make_query(std::span<const Eigen::Vector3d> positions,
                 std::span<const Eigen::Vector3d> normals, std::span<const int> labels,
                 std::span<const std::optional<Surface>> face_surfaces, double spacing,
                 double noise, std::optional<Eigen::Vector3d> sensor, int min_points = 30);

struct SearchOptions {
  int k = 5;                // results returned
  int candidates = 12;      // models that get pose hypotheses
  int scan_features = 8;    // largest scan surfaces used
  int model_features = 16;  // largest model surfaces used
  double angle_tol_deg = 3;
  std::size_t verify_points = 1500;  // scan points (even subsample) that verify a pose
};

struct FaceMatch {
  std::vector<int> scan_faces;   // segmentation faces
  std::vector<int> model_faces;  // CAD faces of the model
};

struct Match {
  std::string path;
  double score = 0;     // harmonic mean of the two coverages
  double coverage = 0;  // scan points within tolerance of the posed model
  // Of the model surfaces the scan touches (facing the scanner), the part it covers
  double model_coverage = 0;
  double rms = 0;    // of the covered scan points' distances
  double rank = 0;   // what results are sorted by: score less 0.1 rms / inlier tolerance
  int surfaces = 0;  // the model's; near-equal ranks: the simplest first unless the scan's points
                     // favour another
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // model -> scan
  std::vector<FaceMatch> faces;
  bool ambiguous = false;
  std::string ambiguity;                        // why
  std::vector<Eigen::Isometry3d> alternatives;  // other poses that explain the scan as well
};

struct SearchResult {
  std::vector<Match> results;      // best first
  int models = 0, candidates = 0;  // in the index, given pose hypotheses
};

SearchResult search(const ModelIndex& index, const Query& query, const SearchOptions& options = {});

// As `cloud2cad search --json` prints it: {results: [{path, score, coverage, model_coverage, rms,
// pose (model to scan, 4 rows of 4), faces: [{scan_faces, model_faces}], ambiguous, ambiguity,
// alternatives: [pose]}], models, candidates}.
nlohmann::json search_json(const SearchResult& result);

}  // namespace c2c::retrieve
