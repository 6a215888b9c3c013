// B-rep benchmark: the whole `convert` pipeline (segmentation, snapping, solid) on synthetic
// scans of the model library, positions only, scored against the original CAD models.
//
//   solid_bench [--points N] [--models a,b,...] [--settings uniform,noisy,3view,1view,3camera]
//   [--detail]
//
// Per setting, the issue-6 criteria: uniform 0.2%: valid closed solid, face count within 10%,
// volume error < 1%, 95th-percentile two-sided distance < 0.3% of the diagonal, no approximate
// edge; uniform 1%: valid closed, volume error < 3%; 3-view 0.2%: valid closed, volume error
// < 5% (a closed but wrong solid is no success); single view:
// open faces whose scan-boundary edges are approximate; 3-view depth camera (the sensor model of
// synth/virtual_scanner.h) 0.2%: as the 3-view scanner.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "c2c/eval/solid_metrics.h"
#include "c2c/pipeline/convert.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/virtual_scanner.h"

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Setting {
  std::string name, label;
  int views = 0;  // 0: uniform sampling
  double noise = 0.002;
  c2c::synth::SensorModel sensor = c2c::synth::SensorModel::kIdeal;
};

}  // namespace

int main(int argc, char** argv) {
  std::size_t points = 100000;
  std::vector<std::string> models;
  std::vector<Setting> all = {{"uniform", "uniform, noise 0.2%", 0, 0.002},
                              {"noisy", "uniform, noise 1%", 0, 0.01},
                              {"3view", "3-view scanner, noise 0.2%", 3, 0.002},
                              {"1view", "single view, noise 0.2%", 1, 0.002},
                              {"3camera", "3-view depth camera, noise 0.2%", 3, 0.002,
                               c2c::synth::SensorModel::kDepthCamera}};
  std::vector<Setting> settings;
  bool detail = false;
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--detail")) detail = true;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--points")) points = std::stoul(argv[i + 1]);
    auto list = [&](std::vector<std::string>& out) {
      std::stringstream ss(argv[i + 1]);
      for (std::string m; std::getline(ss, m, ',');) out.push_back(m);
    };
    if (!std::strcmp(argv[i], "--models")) list(models);
    if (!std::strcmp(argv[i], "--settings")) {
      std::vector<std::string> names;
      list(names);
      for (const auto& n : names)
        for (const auto& s : all)
          if (s.name == n) settings.push_back(s);
    }
  }
  if (models.empty())
    for (const auto& m : c2c::synth::model_library()) models.push_back(m.name);
  if (settings.empty()) settings = all;

  std::cout << "| scans | valid closed | meets the setting's criteria | median volume error | "
               "median p95 distance | "
               "median face ratio | approximate edges | inferred faces | median seconds |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
  for (const Setting& st : settings) {
    int closed = 0, pass = 0, approx = 0, inferred = 0;
    std::vector<double> verr, p95, ratio, secs;
    double count = 0;
    for (std::size_t m = 0; m < models.size(); ++m) {
      const c2c::Shape model = c2c::synth::build_model(models[m]);
      // The model's place in the library seeds its scan: the same scan whatever --models lists.
      const auto& lib = c2c::synth::model_library();
      const std::uint64_t seed =
          1 +
          std::find_if(lib.begin(), lib.end(), [&](const auto& e) { return e.name == models[m]; }) -
          lib.begin();
      const int res = static_cast<int>(std::sqrt(double(points) / std::max(1, st.views) / 0.4));
      c2c::synth::ModelScan scan =
          st.views == 0
              ? c2c::synth::sample_model(model, {.points = points, .noise = st.noise, .seed = seed})
              : c2c::synth::scan_model(
                    model,
                    st.views == 1
                        ? std::vector<c2c::synth::ScanView>{c2c::synth::turntable_views(3)[0]}
                        : c2c::synth::turntable_views(st.views),
                    {.width = res,
                     .height = res,
                     .range_noise = st.noise,
                     .sensor = st.sensor,
                     .seed = seed});
      c2c::PointCloud cloud;
      cloud.positions = std::move(scan.cloud.positions);  // positions only, as from a scanner
      cloud.grid = scan.cloud.grid;
      cloud.sensor_origin = scan.cloud.sensor_origin;
      count += double(cloud.size());
      const auto t0 = std::chrono::steady_clock::now();
      const c2c::ConvertResult r = c2c::convert_scan(cloud);
      secs.push_back(since(t0));
      const c2c::eval::SolidMetrics sm = c2c::eval::compare_solids(model, r.model);
      int n_approx = 0, n_inferred = 0;
      for (const auto& e : r.edges) n_approx += e.kind == c2c::EdgeKind::kApproximate;
      for (const c2c::ConvertFace& f : r.faces) n_inferred += f.inferred;
      approx += n_approx;
      inferred += n_inferred;
      const bool solid = r.note.empty() && sm.valid && sm.closed;
      closed += solid;
      bool ok = false;
      if (st.views == 0 && st.noise < 0.005)
        ok = solid && std::abs(sm.face_ratio - 1) <= 0.1 && sm.volume_error < 0.01 &&
             sm.distance.p95 < 0.003 && n_approx == 0;
      else if (st.views == 0)
        ok = solid && sm.volume_error < 0.03;
      else if (st.views > 1)
        ok = solid && sm.volume_error < 0.05;
      else
        ok = !solid && sm.valid && n_approx > 0;
      pass += ok;
      if (solid) {
        verr.push_back(sm.volume_error);
        p95.push_back(sm.distance.p95);
        ratio.push_back(sm.face_ratio);
      }
      std::cerr << models[m] << " " << st.label << ": " << (ok ? "PASS" : "fail")
                << (solid ? " closed" : " open") << (sm.valid ? " valid" : " INVALID") << ", faces "
                << sm.faces << "/" << sm.model_faces << ", volume error " << sm.volume_error
                << ", p95 " << sm.distance.p95 << ", approximate edges " << n_approx
                << ", inferred " << n_inferred << ", relations " << r.relations.size() << ", "
                << secs.back() << " s" << (r.note.empty() ? "" : " (" + r.note + ")") << "\n";
      if (detail) {
        for (const auto& x : r.relations)
          std::cerr << "  kept " << c2c::relation_name(x.kind) << " " << x.a << " " << x.b << "\n";
        for (const auto& x : r.dropped)
          std::cerr << "  dropped " << c2c::relation_name(x.kind) << " " << x.a << " " << x.b
                    << "\n";
        for (std::size_t i = 0; i < r.faces.size(); ++i) {
          const c2c::ConvertFace& f = r.faces[i];
          std::cerr << "  face " << i << " "
                    << (f.surface ? c2c::kind_name(c2c::kind_of(*f.surface)) : "unknown");
          if (i < r.segmentation.faces.size()) {  // the true face most of its points lie on
            std::map<int, int> votes;
            for (c2c::PointId p : r.segmentation.faces[i].points) ++votes[scan.truth.face[p]];
            const auto top = std::max_element(votes.begin(), votes.end(),
                                              [](auto& a, auto& b) { return a.second < b.second; });
            std::cerr << " points " << r.segmentation.faces[i].points.size() << " (true face "
                      << top->first << ": " << top->second << ")";
          }
          std::cerr << " area " << f.area << " rms " << f.rms_before << " -> " << f.rms_after
                    << (f.inferred ? " inferred" : "") << "\n";
        }
        std::cerr << "  cells " << r.solid.cells << ", inside " << r.solid.inside_cells
                  << ", explained " << r.solid.explained << ", inferred planes "
                  << r.faces.size() - r.segmentation.faces.size() << "; timings:";
        for (const auto& [k, v] : r.timings) std::cerr << " " << k << " " << v;
        std::cerr << "\n";
      }
    }
    auto median = [](std::vector<double> v) {
      if (v.empty()) return std::nan("");
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    std::cout << std::setprecision(3) << "| " << models.size() << " models, " << st.label << ", "
              << std::lround(count / double(models.size()) / 1000) << "k points | " << closed << "/"
              << models.size() << " | " << pass << "/" << models.size() << " | " << median(verr)
              << " | " << median(p95) << " | " << median(ratio) << " | " << approx << " | "
              << inferred << " | " << median(secs) << " |\n";
  }
  return 0;
}
