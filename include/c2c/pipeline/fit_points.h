// One surface through all the points of a scan, as `cloud2cad fit` and the Python module's fit()
// do it (a region a user cut out, as in FreeCAD's "fit cylinder"): the scan's noise estimated,
// PCA normals over 16 neighbours, then the simplest surface that explains the points
// (fit/select_surface.h), or the one kind asked for.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "c2c/core/point_cloud.h"
#include "c2c/fit/select_surface.h"
#include "c2c/neigh/scan_stats.h"

namespace c2c {

struct FitPointsOptions {
  std::string kind = "auto";         // auto, plane, sphere, cylinder, cone or torus
  std::string method = "geometric";  // geometric, seed-svd, seed-svd-simple or taubin
  bool robust = false;               // Huber loss at twice the scan noise (outliers in the region)
};

struct FitPointsResult {
  ScanStats stats;
  Selection selection;
};

// Throws c2c::Error(kUsage) for an unknown kind or method, and kInput naming `where` (the scan)
// when the points support no such surface.
FitPointsResult fit_points(const PointCloud& cloud, const FitPointsOptions& options,
                           const std::string& where);

// The fit as a face of the report schema, with the method, the scan noise and every candidate's
// type, rms, score and veto (why it could not win).
nlohmann::json fit_json(const FitPointsResult& fit, const FitPointsOptions& options);

}  // namespace c2c
