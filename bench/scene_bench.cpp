// Scene benchmark (issue 19): the support found and the objects on it, each converted on its own.
//
//   scene_bench [--real-only | --synthetic-only] [--data DIR]
//
// Real: the labelled Kinect scenes of mOSD (DIR/real/mosd, DIR default ../shared/data; labels
// 1-9 the table, 20-29 the first object, ...): object mean IoU (Hungarian matching), objects of
// 500 points or more found (IoU 0.5 or more), the support's IoU, objects with a closed valid
// solid, seconds. Synthetic: two to five library parts in a row on a table (synth/scene_model.h),
// the depth-camera sensor model, one view and three turntable views, noise 0.2% of the scene's
// diagonal: the same, and with three views, per part, the issue-6 solid criteria (its object's
// solid valid, closed, volume error under 5%).
#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "c2c/eval/scene_metrics.h"
#include "c2c/eval/solid_metrics.h"
#include "c2c/io/read_scan.h"
#include "c2c/pipeline/convert.h"
#include "c2c/synth/scene_model.h"
#include "c2c/synth/virtual_scanner.h"

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int closed_valid(const c2c::ConvertResult& r) {
  int n = 0;
  for (const c2c::ConvertObject& o : r.objects) n += o.closed && o.valid;
  return n;
}

void row(const std::string& name, std::size_t points, const c2c::eval::SceneMetrics& m,
         const c2c::ConvertResult& r, double seconds, const std::string& extra = "") {
  std::cout << std::left << std::setw(44) << name << std::right << std::setw(8) << points
            << std::setw(7) << (r.scene ? "yes" : "no") << std::setw(6) << m.support_iou
            << std::setw(5) << m.found << "/" << std::left << std::setw(3) << m.objects
            << std::right << std::setw(7) << m.mean_iou << std::setw(5) << r.objects.size()
            << std::setw(5) << closed_valid(r) << std::setw(8) << seconds << "  " << extra << "\n";
}

void header() {
  std::cout << std::left << std::setw(44) << "scene" << std::right << std::setw(8) << "points"
            << std::setw(7) << "supp." << std::setw(6) << "IoU" << std::setw(9) << "found"
            << std::setw(7) << "mIoU" << std::setw(5) << "obj" << std::setw(5) << "sol"
            << std::setw(8) << "s"
            << "\n";
}

struct Totals {
  double iou = 0, seconds = 0;
  int scenes = 0, objects = 0, found = 0, solids_ok = 0, parts = 0;
  std::vector<double> times;
  void add(const c2c::eval::SceneMetrics& m, double s) {
    iou += m.mean_iou, seconds += s, ++scenes, objects += m.objects, found += m.found;
    times.push_back(s);
  }
  void print(const std::string& what) {
    std::sort(times.begin(), times.end());
    std::cout << what << ": mean object IoU " << iou / std::max(1, scenes) << ", found " << found
              << "/" << objects << ", median " << (times.empty() ? 0 : times[times.size() / 2])
              << " s, max " << (times.empty() ? 0 : times.back()) << " s";
    if (parts > 0) std::cout << ", parts meeting the solid criteria " << solids_ok << "/" << parts;
    std::cout << "\n\n";
  }
};

void real_scenes(const std::filesystem::path& data) {
  std::cout << "## Real: mOSD Kinect scenes (" << (data / "real/mosd").string() << ")\n";
  header();
  Totals t;
  for (const char* name : {"learn33", "test2", "test31", "test38"}) {
    const std::filesystem::path file = data / "real/mosd" / (std::string(name) + ".pcd");
    if (!std::filesystem::exists(file)) {
      std::cout << name << ": absent\n";
      continue;
    }
    const c2c::PointCloud cloud = c2c::io::read_scan(file);
    std::vector<int> truth;
    for (double l : cloud.attributes.at("label"))
      truth.push_back(l >= 20 ? int(l) / 10 - 2 : l >= 1 ? -1 : -2);
    const auto t0 = std::chrono::steady_clock::now();
    const c2c::ConvertResult r = c2c::convert_scan(cloud);
    const double s = since(t0);
    const c2c::eval::SceneMetrics m = c2c::eval::evaluate_scene(
        truth, r.scene ? r.scene->object_of : std::vector<int>(truth.size(), -2), 500);
    row(name, cloud.size(), m, r, s);
    t.add(m, s);
  }
  t.print("real scenes");
}

void synthetic_scenes() {
  const std::vector<std::vector<std::string>> sets = {
      {"block", "cylinder"},
      {"block_through_hole", "frustum", "pipe"},
      {"boss_plate", "dome", "stepped_shaft", "cylinder"},
      {"block", "slot_block", "capsule", "flange", "cone_pocket"},
      {"l_bracket", "counterbore"},
      {"chamfered_block", "tee", "washer"}};
  for (int views : {1, 3}) {
    std::cout << "## Synthetic: parts on a table, depth camera, " << views
              << (views == 1 ? " view" : " turntable views") << ", noise 0.2%\n";
    header();
    Totals t;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      const c2c::synth::SceneModel scene = c2c::synth::build_scene(sets[k], 0.3);
      const c2c::synth::ModelScan scan =
          c2c::synth::scan_model(scene.shape, c2c::synth::turntable_views(views),
                                 {.width = 400,
                                  .height = 400,
                                  .range_noise = 0.002,
                                  .sensor = c2c::synth::SensorModel::kDepthCamera,
                                  .table = true,
                                  .seed = 10 + k});
      std::vector<int> truth;
      for (int f : scan.truth.face)
        truth.push_back(f == scan.truth.support ? -1 : f >= 0 ? scene.part_of_face[f] : -2);
      c2c::PointCloud cloud;
      cloud.positions = scan.cloud.positions;
      cloud.grid = scan.cloud.grid;
      cloud.sensor_origin = scan.cloud.sensor_origin;
      const auto t0 = std::chrono::steady_clock::now();
      const c2c::ConvertResult r = c2c::convert_scan(cloud);
      const double s = since(t0);
      const c2c::eval::SceneMetrics m = c2c::eval::evaluate_scene(
          truth, r.scene ? r.scene->object_of : std::vector<int>(truth.size(), -2), 200);
      std::string name;
      for (const std::string& p : sets[k]) name += (name.empty() ? "" : "+") + p;
      std::string extra;
      if (views == 3) {
        // Each part against the object most of its points went to.
        for (std::size_t p = 0; p < scene.parts.size(); ++p) {
          std::map<int, std::size_t> votes;
          for (std::size_t i = 0; i < truth.size(); ++i)
            if (truth[i] == int(p) && r.scene && r.scene->object_of[i] >= 0)
              ++votes[r.scene->object_of[i]];
          bool ok = false;
          double error = 1;
          if (!votes.empty()) {
            const int o = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                            return a.second < b.second;
                          })->first;
            const c2c::ConvertObject& object = r.objects[o];
            if (object.closed) {
              const c2c::eval::SolidMetrics sm =
                  c2c::eval::compare_solids(scene.parts[p], object.model, 20000);
              error = sm.volume_error;
              ok = object.valid && sm.closed && error < 0.05;
            }
          }
          ++t.parts;
          t.solids_ok += ok;
          std::ostringstream e;
          e << std::setprecision(2) << error;
          extra += (ok ? " ok:" : " no:") + e.str();
        }
      }
      row(name, cloud.size(), m, r, s, extra);
      t.add(m, s);
    }
    t.print(std::to_string(views) + "-view synthetic scenes");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path data = C2C_SHARED_DATA;
  bool real = true, synthetic = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--real-only")) synthetic = false;
    if (!std::strcmp(argv[i], "--synthetic-only")) real = false;
    if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
  }
  std::cout << std::fixed << std::setprecision(3);
  if (real) real_scenes(data);
  if (synthetic) synthetic_scenes();
}
