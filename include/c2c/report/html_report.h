// The HTML report: one self-contained page (three.js viewer inlined at build time from web/)
// with the scan points coloured by face, kind or residual, the model's shaded mesh and its
// exact/tangent/approximate edges, the face, relation, solid and timing tables, and the places
// where more scanning would help. Opens offline in any browser.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "c2c/brep/tessellation.h"

namespace c2c::report {

struct HtmlScene {
  std::string title;  // shown as the page's heading (usually the scan's file name)
  std::string unit = "MM";
  std::span<const Eigen::Vector3d> positions;
  std::span<const int> labels;               // face id per point, -1 unassigned
  std::span<const double> residuals;         // signed distance to the face per point
  const ShapeMesh* mesh = nullptr;           // the model, or null for none
  std::span<const int> model_faces;          // report face id of each mesh face
  std::optional<Eigen::Vector3d> view_from;  // where the scanner stood, when known: the first view
};

struct HtmlOptions {
  // Larger scans are shown through an even subsample of this many points (the tables keep
  // the full counts): enough to cover a screen, few enough for a software-rendered browser.
  std::size_t max_points = 250'000;
};

// `report` is report.json's content (report_json()); edge kinds come from its "edges".
std::string html_report(const nlohmann::json& report, const HtmlScene& scene,
                        const HtmlOptions& options = {});

}  // namespace c2c::report
