// The model library index behind `cloud2cad index` and `cloud2cad search`: per CAD model, its
// surfaces (CAD faces on one geometric surface merged, slivers and free-form faces left out, the
// largest kept), their adjacency and pairwise relations, whether the part is axisymmetric, and a
// surface sample that verifies pose hypotheses. One versioned JSON file; updating it re-reads
// only the models whose files changed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "c2c/brep/shape.h"
#include "c2c/core/progress.h"
#include "c2c/retrieve/features.h"

namespace c2c::retrieve {

struct Relation {
  int a = 0, b = 0;       // feature indices, a < b
  double angle_deg = -1;  // between directions; -1 when either has none
  double distance = 0;    // between anchors
  bool adjacent = false;  // the surfaces share a CAD edge
};

struct IndexedModel {
  std::string path;  // absolute, as found under the indexed folder
  std::uintmax_t file_size = 0;
  std::int64_t mtime = 0;  // file modification time, in the file clock's ticks
  std::string error;       // why the file could not be indexed (it is not retried until it changes)
  int cad_faces = 0;
  double diagonal = 0, area = 0;
  std::vector<Feature> features;  // largest first
  std::vector<Relation> relations;
  // All surfaces of revolution about one axis (planes across it): rotation about it is free.
  // (For a spherical part axis_point is the centre.)
  bool axisymmetric = false;
  bool spherical = false;  // concentric spheres only: every rotation about the centre is free
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero(), axis_dir = Eigen::Vector3d::Zero();
  // Surface sample (area-uniform, on the exact surfaces), with outward normals and the feature
  // each point lies on (-1: a face left out).
  std::vector<Eigen::Vector3f> samples, sample_normals;
  std::vector<std::int32_t> sample_feature;
};

struct IndexOptions {
  int samples = 4096;
  double sliver_fraction = 0.002;  // surfaces below this share of the model's area are left out
  int max_features = 40;
};

struct ModelIndex {
  static constexpr int kVersion = 1;
  IndexOptions options;
  std::vector<IndexedModel> models;  // sorted by path
};

IndexedModel describe_model(const Shape& shape, const IndexOptions& options = {});

struct IndexUpdate {
  int added = 0, updated = 0, unchanged = 0, removed = 0, failed = 0;
};

// Brings `index` up to date with every .step/.stp/.iges/.igs/.brep file under `dir` (symbolic
// links followed, loops skipped). Throws c2c::Error(kFileNotFound) when dir is not a folder.
IndexUpdate update_index(ModelIndex& index, const std::filesystem::path& dir,
                         const ProgressFn& progress = {});

void save_index(const ModelIndex& index, const std::filesystem::path& path);

// `cloud2cad index DIR -o LIBRARY`: `index` becomes the index file `library` (new when it does
// not exist; a file there that is not an index is refused, never replaced) brought up to date
// with `dir`, and is saved back to it.
IndexUpdate index_folder(ModelIndex& index, const std::filesystem::path& dir,
                         const std::filesystem::path& library, const ProgressFn& progress = {});
// Throws c2c::Error(kFormat) naming the file when it is not an index of this version, or naming
// the file and the field when a value is malformed (feature indices, samples, surfaces: search
// trusts what this returns).
ModelIndex load_index(const std::filesystem::path& path);
ModelIndex index_from_json(const nlohmann::json& doc, const std::string& where);

}  // namespace c2c::retrieve
