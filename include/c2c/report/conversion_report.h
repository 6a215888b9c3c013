// report.json of a conversion, in the contract of ARCHITECTURE.md: points, spacing, noise, faces
// (id, type, params, points, rms, max_error, area, inferred), relations, edges, solid, timings.
#pragma once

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
};

struct SolidReport {
  bool closed = false;
  bool valid = false;
  double volume = 0;
  double area = 0;
  std::string note;  // why there is no closed solid, when there is none
};

struct ConversionReport {
  std::size_t points = 0;
  double spacing = 0;
  double noise = 0;
  std::vector<ReportFace> faces;  // id = index
  SolidReport solid;
  std::vector<std::pair<std::string, double>> timings;  // seconds per stage, in order
};

nlohmann::json report_json(const ConversionReport& r);

}  // namespace c2c::report
