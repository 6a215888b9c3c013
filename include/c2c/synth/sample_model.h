// Synthetic scans of CAD models with ground truth, as the seed validated its system ("faceting CAD
// models, adding noise"): area-uniform samples over every face, each projected onto the face's
// exact surface, with its outward normal; Gaussian noise and uniform outliers; per-point face and
// surface-group ids. Points are shuffled so their order says nothing about their faces.
#pragma once

#include <cstdint>
#include <vector>

#include "c2c/brep/face_analysis.h"
#include "c2c/brep/shape.h"
#include "c2c/core/point_cloud.h"

namespace c2c::synth {

struct ModelSampleOptions {
  std::size_t points = 100000;  // including outliers
  double noise = 0;             // Gaussian sigma per coordinate, as a fraction of the bbox diagonal
  double outliers = 0;          // fraction of the points that are uniform in the (padded) bbox
  std::uint64_t seed = 1;
};

struct GroundTruth {
  std::vector<int> face;   // per point: face id, -1 for an outlier
  std::vector<int> group;  // per point: surface-group id, -1 for an outlier
  std::vector<FaceInfo> faces;
  double volume = 0;
  double area = 0;
  double diagonal = 0;  // of the model's bounding box (a table does not count)
  int support = -1;     // the face id of the table the model stands on, or -1
};

struct ModelScan {
  PointCloud cloud;  // positions and outward normals (exact, before noise)
  GroundTruth truth;
};

// Throws c2c::Error(kInput) for a shape without faces.
ModelScan sample_model(const Shape& model, const ModelSampleOptions& options = {});

}  // namespace c2c::synth
