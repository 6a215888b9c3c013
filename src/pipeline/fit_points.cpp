#include "c2c/pipeline/fit_points.h"

#include <algorithm>

#include "c2c/core/error.h"
#include "c2c/fit/surface_json.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"

namespace c2c {

namespace {

FitMethod method_of(const std::string& name) {
  if (name == "geometric") return FitMethod::kGeometric;
  if (name == "seed-svd") return FitMethod::kSeedSvd;
  if (name == "seed-svd-simple") return FitMethod::kSeedSvdSimple;
  if (name == "taubin") return FitMethod::kTaubin;
  throw Error(ErrorCode::kUsage,
              "unknown fit method '" + name + "' (geometric, seed-svd, seed-svd-simple or taubin)");
}

std::vector<SurfaceKind> kinds_of(const std::string& name) {
  if (name == "auto") return SelectOptions{}.kinds;
  for (SurfaceKind k : SelectOptions{}.kinds)
    if (kind_name(k) == name) return {k};
  throw Error(ErrorCode::kUsage,
              "unknown surface kind '" + name + "' (auto, plane, sphere, cylinder, cone or torus)");
}

}  // namespace

FitPointsResult fit_points(const PointCloud& cloud, const FitPointsOptions& options,
                           const std::string& where) {
  SelectOptions opt;
  opt.method = method_of(options.method);
  opt.kinds = kinds_of(options.kind);
  const KnnIndex index(cloud.positions);
  FitPointsResult out;
  out.stats = compute_scan_stats(cloud.positions, index);
  const int k = static_cast<int>(std::min<std::size_t>(16, cloud.size() - 1));
  const std::vector<Eigen::Vector3d> normals =
      scan_normals(cloud, knn_graph(cloud.positions, index, {.k = k}));
  opt.noise = out.stats.noise > 0 ? std::optional<double>(out.stats.noise) : std::nullopt;
  if (options.robust)
    opt.geometric.huber_scale = 2.0 * std::max(out.stats.noise, 1e-12 * out.stats.bbox.diagonal());
  auto sel = select_surface({cloud.positions, normals}, opt);
  if (!sel)
    throw Error(ErrorCode::kInput,
                where + ": the " + std::to_string(cloud.size()) + " points do not support " +
                    (options.kind == "auto" ? "any surface" : "a " + options.kind) +
                    " (no fit with a real, finite " +
                    (options.kind == "cone" ? "apex and half-angle" : "radius") + ")");
  out.selection = std::move(*sel);
  return out;
}

nlohmann::json fit_json(const FitPointsResult& fit, const FitPointsOptions& options) {
  const Selection& sel = fit.selection;
  nlohmann::json j = face_json(sel.best);
  j["method"] = options.method;
  j["noise"] = fit.stats.noise;
  nlohmann::json cands = nlohmann::json::array();
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    cands.push_back({{"type", kind_name(kind_of(sel.candidates[i].surface))},
                     {"rms", sel.candidates[i].rms},
                     {"score", sel.scores[i]}});
    if (!sel.vetoes[i].empty()) cands.back()["veto"] = sel.vetoes[i];
  }
  j["candidates"] = cands;
  return j;
}

}  // namespace c2c
