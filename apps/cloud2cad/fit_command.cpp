// cloud2cad fit SCAN: one surface through all the points of a scan (a region a user cut out, as
// in FreeCAD's "fit cylinder"), printed as a face of the report schema.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "c2c/core/error.h"
#include "c2c/fit/select_surface.h"
#include "c2c/fit/surface_json.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"
#include "c2c/neigh/scan_stats.h"
#include "commands.h"

namespace c2c::cli {

namespace {

struct FitArgs {
  ScanInput input;
  std::string kind = "auto";
  std::string method = "geometric";
  bool json = false;
  bool robust = false;
};

void run_fit(const Globals& g, const FitArgs& a) {
  const PointCloud cloud = a.input.read(g);
  const KnnIndex index(cloud.positions);
  const ScanStats stats = compute_scan_stats(cloud.positions, index);
  const int k = static_cast<int>(std::min<std::size_t>(16, cloud.size() - 1));
  const std::vector<Eigen::Vector3d> normals =
      scan_normals(cloud, knn_graph(cloud.positions, index, {.k = k}));

  SelectOptions opt;
  opt.noise = stats.noise > 0 ? std::optional<double>(stats.noise) : std::nullopt;
  if (a.robust)
    opt.geometric.huber_scale = 2.0 * std::max(stats.noise, 1e-12 * stats.bbox.diagonal());
  if (a.method == "seed-svd")
    opt.method = FitMethod::kSeedSvd;
  else if (a.method == "seed-svd-simple")
    opt.method = FitMethod::kSeedSvdSimple;
  else if (a.method == "taubin")
    opt.method = FitMethod::kTaubin;
  if (a.kind != "auto") {
    for (int i = 0; i < 5; ++i)
      if (kind_name(static_cast<SurfaceKind>(i)) == a.kind)
        opt.kinds = {static_cast<SurfaceKind>(i)};
  }
  const auto sel = select_surface({cloud.positions, normals}, opt);
  if (!sel)
    throw Error(ErrorCode::kInput, a.input.path.string() + ": the " + std::to_string(cloud.size()) +
                                       " points do not support " +
                                       (a.kind == "auto" ? "any surface" : "a " + a.kind) +
                                       " (no fit with a real, finite " +
                                       (a.kind == "cone" ? "apex and half-angle" : "radius") + ")");
  const FitResult& best = sel->best;
  if (a.json) {
    nlohmann::json j = face_json(best);
    j["method"] = a.method;
    j["noise"] = stats.noise;
    nlohmann::json cands = nlohmann::json::array();
    for (std::size_t i = 0; i < sel->candidates.size(); ++i) {
      cands.push_back({{"type", kind_name(kind_of(sel->candidates[i].surface))},
                       {"rms", sel->candidates[i].rms},
                       {"score", sel->scores[i]}});
      if (!sel->vetoes[i].empty()) cands.back()["veto"] = sel->vetoes[i];  // why it could not win
    }
    j["candidates"] = cands;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::ostringstream os;
  os << std::setprecision(8);
  os << "type        " << kind_name(kind_of(best.surface)) << '\n';
  const nlohmann::json params = surface_params_json(best.surface);
  for (const auto& [name, v] : params.items())
    os << std::left << std::setw(12) << name << " " << v.dump() << '\n';
  os << "points      " << best.residuals.size() << '\n'
     << "rms         " << best.rms << "  (scan noise " << stats.noise << ")\n"
     << "max_error   " << best.max_error << '\n';
  for (const auto& [name, v] : best.std_errors) os << "std_error   " << name << " " << v << '\n';
  std::cout << os.str();
}

}  // namespace

void add_fit_command(CLI::App& app, const Globals& g) {
  auto* cmd = app.add_subcommand("fit",
                                 "Fit one surface to all points of a scan and print its "
                                 "CAD parameters");
  auto a = std::make_shared<FitArgs>();
  a->input.add_to(*cmd);
  cmd->add_option("--kind", a->kind,
                  "Surface kind, or auto to choose the simplest that explains the data")
      ->check(CLI::IsMember({"auto", "plane", "sphere", "cylinder", "cone", "torus"}))
      ->default_val("auto");
  cmd->add_option(
         "--method", a->method,
         "geometric (type-specific + Levenberg-Marquardt), seed-svd (the seed's reduced-basis "
         "SVD, Pratt basis), seed-svd-simple, or taubin")
      ->check(CLI::IsMember({"geometric", "seed-svd", "seed-svd-simple", "taubin"}))
      ->default_val("geometric");
  cmd->add_flag("--robust", a->robust,
                "Huber loss at twice the scan noise (outliers in the region)");
  cmd->add_flag("--json", a->json, "Print JSON (the report schema's face) instead of text");
  cmd->callback([&g, a] { run_fit(g, *a); });
}

}  // namespace c2c::cli
