// Noise characterisation of the surface fitters (the seed's recommendation 3): for a sweep of noise
// (0 to 2% of the object size) and coverage (full, half, a 30-degree arc / 8% cap), the rate of
// correct kind and the median parameter errors of the seed's reduced-basis SVD quadric (Pratt and
// simple bases), Taubin's quadric, and the type-specific fits with geometric refinement.
// Prints a Markdown table.   fit_bench [--trials N] [--points N]
#include <algorithm>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <string>

#include "c2c/eval/param_error.h"
#include "c2c/fit/select_surface.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/neighborhoods.h"
#include "c2c/neigh/normals.h"
#include "c2c/synth/sample_surface.h"

namespace {

using namespace c2c;

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Cell {
  int correct = 0, total = 0, torus_correct = 0, torus_total = 0;
  std::vector<double> radius, angle, micros;
};

}  // namespace

int main(int argc, char** argv) {
  int trials = 20, points = 1000;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials")) trials = std::stoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--points")) points = std::stoi(argv[i + 1]);
  }
  const std::vector<std::pair<FitMethod, std::string>> methods = {
      {FitMethod::kSeedSvd, "seed SVD, Pratt basis"},
      {FitMethod::kSeedSvdSimple, "seed SVD, simple basis"},
      {FitMethod::kTaubin, "Taubin"},
      {FitMethod::kGeometric, "type-specific + LM"}};
  const double noises[] = {0, 0.001, 0.005, 0.01, 0.02};
  const std::pair<double, const char*> coverages[] = {
      {1.0, "full"}, {0.5, "half"}, {30.0 / 360, "30 deg"}};
  std::cout
      << "| method | coverage | noise | correct kind (plane, sphere, cylinder, cone) | torus | "
         "median radius error | median axis error (deg) | median time per selection |\n"
         "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [method, name] : methods) {
    for (const auto& [coverage, cov_name] : coverages) {
      for (double noise : noises) {
        Cell cell;
        std::mt19937_64 rng(1234);
        for (int kind_i = 0; kind_i < 5; ++kind_i) {
          const auto kind = static_cast<SurfaceKind>(kind_i);
          for (int t = 0; t < trials; ++t) {
            const Surface truth = synth::random_surface(kind, 1.0, rng);
            const double size = synth::surface_size(truth);
            const double cov = kind == SurfaceKind::kPlane ? 1.0 : coverage;
            const synth::Sample s = synth::sample_surface(truth, cov, points, noise * size, rng);
            std::vector<Eigen::Vector3d> normals;
            if (method == FitMethod::kGeometric) {
              const KnnIndex index(s.points);
              normals = estimate_normals(s.points, knn_graph(s.points, index, {.k = 16}));
            }
            SelectOptions opt;
            opt.method = method;
            const auto t0 = std::chrono::steady_clock::now();
            const auto sel = select_surface({s.points, normals}, opt);
            cell.micros.push_back(
                std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                    .count());
            const bool ok = sel && kind_of(sel->best.surface) == kind;
            if (kind == SurfaceKind::kTorus) {
              ++cell.torus_total;
              cell.torus_correct += ok;
            } else {
              ++cell.total;
              cell.correct += ok;
            }
            if (ok && kind != SurfaceKind::kPlane) {
              const eval::ParamError e = eval::compare_surfaces(sel->best.surface, truth, size);
              if (kind != SurfaceKind::kCone) cell.radius.push_back(e.radius);
              cell.angle.push_back(e.angle * 180 / std::numbers::pi);
            }
          }
        }
        std::cout << std::setprecision(3) << "| " << name << " | " << cov_name << " | "
                  << noise * 100 << "% | " << 100.0 * cell.correct / cell.total << "% | "
                  << (method == FitMethod::kGeometric
                          ? std::to_string(100 * cell.torus_correct / cell.torus_total) + "%"
                          : std::string("n/a (no quadric)"))
                  << " | " << median(cell.radius) * 100 << "% | " << median(cell.angle) << " | "
                  << median(cell.micros) / 1000 << " ms |\n";
      }
    }
  }
  return 0;
}
