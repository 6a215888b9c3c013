// The conversion pipeline behind `cloud2cad convert` (and its benchmarks): neighbourhoods and
// scan statistics, normals, segmentation by surface fitting, relation snapping, and a closed
// B-rep solid, or, where the scan supports none, an open set of trimmed faces whose scan-derived
// edges are approximate. Writes nothing: the caller exports the model and the report.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "c2c/brep/shape.h"
#include "c2c/brep/solid.h"
#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/neigh/scan_stats.h"
#include "c2c/report/conversion_report.h"
#include "c2c/segment/segmentation.h"
#include "c2c/snap/snap.h"

namespace c2c {

struct ConvertOptions {
  SegmentOptions segment;
  bool reestimate_normals = false;  // ignore normals the scan carries
  bool snap = true;                 // snap near-relations to exact ones
  bool solid = true;                // try a closed solid (else trimmed faces only)
  // A solid closed by faces the scan did not see is kept while those cover at most this much
  // of its area; beyond, the scan is too partial and the result is open faces.
  double max_inferred_area = 0.45;
  // ... and while at least this fraction of the faces' points lie on its boundary.
  double min_explained = 0.8;
  // A single range image shows one side: a solid its surfaces close by themselves (a sphere, a
  // torus) must have this fraction of the points on its boundary, as nothing unseen is inferred.
  double min_explained_one_view = 0.95;
  // Seconds for every attempt at the solid together (the segmentation's --time-limit, when
  // set, bounds it too): past it the result is the open faces.
  double solid_time_limit_s = 12;
};

struct ConvertResult {
  ScanStats stats;
  std::vector<Eigen::Vector3d> normals;  // per point, oriented out of the material where known
  Segmentation segmentation;
  SnapResult snap;                      // surfaces after snapping (input order = faces)
  SolidResult solid;                    // shape null when no solid was made
  Shape model;                          // the solid, or the open set of trimmed faces
  std::vector<Surface> inferred_faces;  // closing planes the solid uses (no points saw them)
  // Per segmentation face, then per inferred face: area in the model, and whether no point
  // supports it there.
  std::vector<double> face_area;
  std::vector<bool> face_inferred;
  std::vector<SolidEdge> edges;     // of the model
  std::vector<int> model_face_ids;  // report face id of each model face (TopExp order)
  std::string note;                 // why the model is not a closed solid, when it is not
  std::vector<std::pair<std::string, double>> timings;  // seconds per stage
};

ConvertResult convert_scan(const PointCloud& cloud, const ConvertOptions& options = {},
                           const ProgressFn& progress = {});

// report.json content of a conversion (ARCHITECTURE.md contract).
report::ConversionReport conversion_report(const ConvertResult& r);

}  // namespace c2c
