// report.json of a conversion, in the contract of ARCHITECTURE.md: points, spacing, noise, faces
// (id, type, params, points, rms, max_error, area, inferred), relations, edges, solid, timings;
// and beyond it: rescan (where more scanning would help), files, model_faces, and for a scene
// its support and objects.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "c2c/fit/surface.h"

namespace c2c::report {

struct ReportFace {
  std::optional<Surface> surface;  // nullopt: "unknown"
  std::size_t points = 0;
  double rms = 0;
  double max_error = 0;
  double area = 0;
  bool inferred = false;
  std::string kind_rule;  // SegmentFace::kind_rule; empty for unknown and inferred faces
};

// The model file as a CAD program reading it finds it (STEP, IGES and BREP files).
struct ReadBack {
  int solids = 0;
  int faces = 0;
  bool valid = false;  // BRepCheck_Analyzer accepts what was read
  double volume = 0;
};

struct SolidReport {
  bool closed = false;
  // BRepCheck_Analyzer accepts the model; for a closed solid written to a CAD file, the file read
  // back holds as many solids, valid, of the same volume
  bool valid = false;
  int solids = 0;  // in the model
  double volume = 0;
  double area = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  // unit density, about the centroid
  std::string repair;                 // what ShapeFix changed after the exact construction
  std::string note;                   // why there is no closed solid, when there is none
  std::optional<ReadBack> read_back;  // of a closed solid's CAD file
  // Bodies of inside cells apart from the part's that were left out (a part is one body):
  // slivers beside it, balls of a misfit surface; written only when there were some.
  int dropped_bodies = 0;
};
struct ReportRelation {
  std::string
      kind;  // parallel, perpendicular, coplanar, coaxial, concentric, equal_radius, tangent
  int a = -1, b = -1;
  double rms_change = 0;  // largest growth of the two faces' rms the snap caused
};
struct ReportEdge {
  int a = -1, b = -1;  // face ids; -1: the scan boundary
  std::string kind;    // exact, tangent, approximate
  double length = 0;
};

// A place where more scanning would help: points no face explains well (high_residual), no
// surface at all (unexplained), a face with far fewer points than its area needs (low_density),
// or a face no point saw (inferred).
struct ScanHint {
  std::string kind;  // high_residual, unexplained, low_density, inferred
  int face = -1;     // the face concerned, -1 for none
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  std::size_t points = 0;  // points concerned (0 for an inferred face)
  std::string note;        // one line for a person
};

// A scene's support (the face the objects stand on) and its plane, normal toward the objects.
struct SupportReport {
  int face = -1;
  Plane plane;
};

// An object of a scene: its faces (seen, then inferred), points, box and solid.
struct ObjectReport {
  std::vector<int> faces;
  std::size_t points = 0;
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero(), bbox_max = Eigen::Vector3d::Zero();
  bool closed = false;
  bool valid = false;
  double volume = 0;  // 0 when not closed
  double area = 0;
  std::vector<int> inferred_faces;
  std::string note;        // why it is not a closed solid, when it is not
  int dropped_bodies = 0;  // SolidReport::dropped_bodies of its solid
};

// Where the conversion's inputs and outputs are, so that `cloud2cad report` can rebuild views.
struct ReportFiles {
  std::string scan, model, labels;  // absolute paths; empty when not written
  std::string unit = "MM";
  std::string unit_source;  // "given" (--unit), or the rule that inferred it (io::infer_unit)
};

struct ConversionReport {
  std::size_t points = 0;
  double spacing = 0;
  // The noise sigma the faces were judged against (Segmentation::noise): the scan's local
  // estimate, or what its faces showed where that was clearly more.
  double noise = 0;
  std::string noise_rule;         // how that noise was found (Segmentation::noise_rule)
  std::vector<ReportFace> faces;  // id = index
  std::vector<ReportRelation> relations;
  std::vector<ReportEdge> edges;
  SolidReport solid;
  std::vector<std::pair<std::string, double>> timings;  // seconds per stage, in order
  std::vector<ScanHint> rescan;
  ReportFiles files;
  std::vector<int> model_faces;  // report face id of each model face, in the model's face order
  // Of a scene (segment/scene.h): then `solid` describes the objects' solids together.
  std::optional<SupportReport> support;
  std::vector<ObjectReport> objects;  // id = index
};

nlohmann::json report_json(const ConversionReport& r);

// report.json read back (report_json's inverse, "total" of the timings left out): every field is
// checked where it is read, face ids against the faces, so that a damaged or hand-edited report
// gives c2c::Error(kFormat) naming `where` and the field, never a crash or a wrong page. Only
// "faces" is required.
ConversionReport report_from_json(const nlohmann::json& doc, const std::string& where);
// The same from a file (kFileNotFound, kIo, kFormat naming the file).
ConversionReport read_report(const std::filesystem::path& path);

}  // namespace c2c::report
