// The conversion pipeline behind `cloud2cad convert` (and its benchmarks): neighbourhoods and
// scan statistics, normals, segmentation by surface fitting, relation snapping, and a closed
// B-rep solid, or, where the scan supports none, an open set of trimmed faces whose scan-derived
// edges are approximate. Writes nothing: the caller exports the model and the report.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "c2c/brep/closure.h"
#include "c2c/brep/shape.h"
#include "c2c/brep/solid.h"
#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/neigh/scan_stats.h"
#include "c2c/report/conversion_report.h"
#include "c2c/retrieve/search.h"
#include "c2c/segment/scene.h"
#include "c2c/segment/segmentation.h"
#include "c2c/snap/snap.h"

namespace c2c {

struct ConvertOptions {
  SegmentOptions segment;
  bool reestimate_normals = false;  // ignore normals the scan carries
  bool snap = true;                 // snap near-relations to exact ones
  bool solid = true;                // try a closed solid (else trimmed faces only)
  // Look for a support with objects on it (segment/scene.h) and convert each object on its own;
  // off, or where none is found, the scan is one part.
  bool scene = true;
  bool keep_support = false;  // a scene's model holds the support as a face too
  // Which solid the scan supports. convert_scan sets its density and one_view from the scan;
  // the segmentation's --time-limit, when set, bounds its time limit too.
  ClosureOptions closure;
};

// A face of the conversion. One face id names it everywhere below and in report.json: the
// segmentation's faces first (the labels' ids, unknown regions included), then the closing
// planes the solid uses.
struct ConvertFace {
  std::optional<Surface> surface;        // exact, after snapping; none for an unknown region
  double rms_before = 0, rms_after = 0;  // of snapping's fit (its subsample); equal if unsnapped
  double area = 0;                       // in the model
  bool inferred = false;                 // no point supports it in the model
};

// An object of a scene: what stands on the support, converted on its own.
struct ConvertObject {
  std::vector<int> faces;       // face ids: its segmentation faces, then its solid's closing faces
  std::vector<PointId> points;  // ascending
  BoundingBox bbox;             // of its points
  bool closed = false;          // its model is a closed solid ...
  bool valid = false;           // ... that BRepCheck accepts (SolidResult::valid)
  MassProperties mass;          // of its solid (zero when not closed)
  std::vector<int> inferred_faces;  // face ids of its solid's faces that no point of it supports
  std::string note;                 // why it is not a closed solid, when it is not
  int dropped_bodies = 0;           // SolidResult::dropped_bodies of its solid
  Shape model;                      // its part of the model: its solid, or its trimmed faces
};

struct ConvertResult {
  ScanStats stats;
  std::vector<Eigen::Vector3d> normals;  // per point, oriented out of the material where known
  Segmentation segmentation;
  std::vector<ConvertFace> faces;   // by face id
  std::vector<Relation> relations;  // snapped, between face ids
  std::vector<Relation> dropped;    // detected but not honoured
  // The closure's solid (shape null when none was kept); its faces' `source` are face ids, its
  // edges are the model's `edges` when it is the model.
  SolidResult solid;
  // Of a scene (when one was found; its point ids and object_of in input order): the model holds
  // one part per object, in order (its solid or its trimmed faces), then the support's face when
  // it is kept; and `solid` describes them together.
  std::optional<Scene> scene;
  std::vector<ConvertObject> objects;
  Shape model;                      // the solid, or the open set of trimmed faces
  std::vector<SolidEdge> edges;     // of the model, between face ids
  std::vector<int> model_face_ids;  // face id of each model face (TopExp order)
  std::string note;                 // why the model is not a closed solid, when it is not
  std::vector<std::pair<std::string, double>> timings;  // seconds per stage

  // The surface of each segmentation face (the labels' ids), as the model search takes them.
  std::vector<std::optional<Surface>> label_surfaces() const;
};

ConvertResult convert_scan(const PointCloud& cloud, const ConvertOptions& options = {},
                           const ProgressFn& progress = {});

// report.json content of a conversion (ARCHITECTURE.md contract).
report::ConversionReport conversion_report(const ConvertResult& r);

// The model search's query of a scan (`cloud2cad search SCAN`): its segmentation and snapped
// surfaces, no solid.
retrieve::Query scan_query(const PointCloud& cloud, const ProgressFn& progress = {});

}  // namespace c2c
