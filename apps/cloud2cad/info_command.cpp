// cloud2cad info SCAN: what a scan holds and how it was sampled.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/scan_stats.h"
#include "commands.h"

namespace c2c::cli {

namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void run_info(const Globals& g, const ScanInput& input, bool json) {
  const PointCloud cloud = input.read(g);
  const KnnIndex index(cloud.positions);
  const ScanStats stats = compute_scan_stats(cloud.positions, index);
  std::vector<std::string> attrs;
  if (cloud.has_normals()) attrs.push_back("normals");
  if (cloud.has_colors()) attrs.push_back("colors");
  if (cloud.has_intensities()) attrs.push_back("intensity");
  for (const auto& [name, v] : cloud.attributes) attrs.push_back(name);
  if (json) {
    nlohmann::json j = {
        {"file", input.path.string()},
        {"points", cloud.size()},
        {"triangles", cloud.triangles.size()},
        {"attributes", attrs},
        {"bbox", {{"min", vec(stats.bbox.min)}, {"max", vec(stats.bbox.max)}}},
        {"diagonal", stats.bbox.diagonal()},
        {"spacing", stats.spacing},
        {"noise", stats.noise},
    };
    if (cloud.grid) j["grid"] = {{"width", cloud.grid->width}, {"height", cloud.grid->height}};
    if (cloud.sensor_origin) j["sensor_origin"] = vec(*cloud.sensor_origin);
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::ostringstream os;
  os << std::setprecision(6);
  os << "file        " << input.path.string() << '\n' << "points      " << cloud.size() << '\n';
  if (cloud.is_mesh()) os << "triangles   " << cloud.triangles.size() << '\n';
  if (cloud.grid) os << "grid        " << cloud.grid->width << " x " << cloud.grid->height << '\n';
  os << "attributes  ";
  if (attrs.empty()) os << "(positions only)";
  for (std::size_t i = 0; i < attrs.size(); ++i) os << (i ? ", " : "") << attrs[i];
  const auto& b = stats.bbox;
  os << "\nbbox min    " << b.min.x() << ' ' << b.min.y() << ' ' << b.min.z() << '\n'
     << "bbox max    " << b.max.x() << ' ' << b.max.y() << ' ' << b.max.z() << '\n'
     << "diagonal    " << b.diagonal() << '\n'
     << "spacing     " << stats.spacing << "  (median nearest-neighbour distance)\n"
     << "noise       " << stats.noise << "  (robust sigma about the local surface)\n";
  std::cout << os.str();
}

}  // namespace

void add_info_command(CLI::App& app, const Globals& g) {
  auto* cmd = app.add_subcommand("info",
                                 "Print what a scan holds: counts, attributes, bbox, "
                                 "spacing and noise");
  auto input = std::make_shared<ScanInput>();
  auto json = std::make_shared<bool>(false);
  input->add_to(*cmd);
  cmd->add_flag("--json", *json, "Print JSON instead of text");
  cmd->callback([&g, input, json] { run_info(g, *input, *json); });
}

}  // namespace c2c::cli
