// Model search benchmark (issue 8): a library of the synthetic test parts at several scales
// (same shapes, different sizes: sizes must decide), indexed by cloud2cad; queries are single
// range images of every library model (3 views each, noise 0.2% of the diagonal) under a random
// rigid pose. Per query: top-1 model, rotation and translation error of the pose (up to the
// part's own symmetries), search time after segmentation. Each query's scan and pose come from a
// seed of its model's name, scale and view alone, so any --models or --scales list gives a query
// the scan and pose it has in the full run.
//
// Side by side, when Open3D is present, the peer: FPFH features + RANSAC global registration
// (+ point-to-plane ICP) against every model, on the first view of each part at the first scale
// (at most --baseline-queries of them). Both get the scanner's exact normals with the scan. The
// peer's model side is computed once before the queries and timed apart: each model's surface
// sample from the index (4096 points, spacing sqrt(area / points)) with its normals and FPFH
// features (radius 5 spacings). Its query time is the query side alone, for every model: the scan
// downsampled to the model's spacing, its FPFH, RANSAC over feature matches (mutual filter,
// 1.5 spacings, edge-length and distance checks, 100000 iterations), ICP, and the overlap both
// ways that ranks the models.
//
//   retrieve_bench [--scales 1,0.8,1.25] [--models a,b,...] [--views 3] [--baseline-queries N]
//                  [--detail]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "c2c/brep/solid.h"
#include "c2c/core/draws.h"
#include "c2c/export/write_shape.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/pipeline/convert.h"
#include "c2c/retrieve/model_index.h"
#include "c2c/retrieve/search.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/virtual_scanner.h"

#ifdef C2C_BENCH_WITH_OPEN3D
#include <open3d/Open3D.h>
#endif

namespace {

using V = Eigen::Vector3d;
using Pose = Eigen::Isometry3d;
constexpr double kDeg = 180 / 3.14159265358979323846;

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

// Rotations about the sample centroid that map the part onto itself: among the 24 that permute
// its principal axes (with signs), those that carry the surface sample onto itself.
struct Symmetry {
  V centroid = V::Zero();
  std::vector<Eigen::Matrix3d> rotations;
};

Symmetry symmetries(const c2c::retrieve::IndexedModel& m, const c2c::Shape& shape) {
  // The solid's centre of mass and axes of inertia: exact, and kept by every symmetry.
  const c2c::MassProperties mp = c2c::mass_properties(shape);
  Symmetry s;
  s.centroid = mp.centroid;
  const Eigen::Matrix3d E = mp.principal_axes;
  std::vector<V> pts;
  for (const auto& p : m.samples) pts.push_back(p.cast<double>());
  const c2c::KnnIndex tree(pts);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<c2c::Neighbor> nn;
  // Q is a symmetry when 97% of the rotated sample lies on the surface (point-to-plane distance
  // to one of the nearest samples under 0.3% of the diagonal, with the same normal).
  auto ok = [&](const Eigen::Matrix3d& Q) {
    std::size_t good = 0, total = 0;
    for (std::size_t i = 0; i < pts.size(); i += 2, ++total) {
      const V y = s.centroid + Q * (pts[i] - s.centroid);
      tree.nearest(y, 6, nn);
      const V ny = Q * m.sample_normals[i].cast<double>();
      good += std::any_of(nn.begin(), nn.end(), [&](const c2c::Neighbor& b) {
        const V n = m.sample_normals[b.id].cast<double>();
        return std::abs(n.dot(y - pts[b.id])) < 0.003 * m.diagonal && n.dot(ny) > 0.9;
      });
    }
    return good >= 0.97 * total;
  };
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) P(r, p[r]) = (signs >> r & 1) ? -1 : 1;
      if (P.determinant() < 0) continue;
      const Eigen::Matrix3d Q = E * P * E.transpose();
      if (ok(Q)) s.rotations.push_back(Q);
    }
  if (s.rotations.empty()) s.rotations.push_back(Eigen::Matrix3d::Identity());
  return s;
}

// Pose error up to the part's symmetries (for an axisymmetric part, rotation about its axis is
// no error): degrees, and the distance the part's centre lands from the truth / diagonal.
std::pair<double, double> pose_error(const Pose& est, const Pose& truth,
                                     const c2c::retrieve::IndexedModel& m, const Symmetry& sym) {
  if (m.spherical) return {0.0, (est * m.axis_point - truth * m.axis_point).norm() / m.diagonal};
  double deg = 1e9;
  for (const Eigen::Matrix3d& Q : sym.rotations) {
    const Eigen::Matrix3d Rt = truth.linear() * Q;
    if (m.axisymmetric) {
      const double c = (est.linear() * m.axis_dir).dot(Rt * m.axis_dir);
      deg = std::min(deg, std::acos(std::clamp(c, -1.0, 1.0)) * kDeg);
    } else {
      deg =
          std::min(deg, std::abs(Eigen::AngleAxisd(est.linear().transpose() * Rt).angle()) * kDeg);
    }
  }
  return {deg, (est * sym.centroid - truth * sym.centroid).norm() / m.diagonal};
}

Pose random_pose(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-scale, scale);
  Pose T = Pose::Identity();
  const std::array<double, 4> q = c2c::draws<4>(g, rng);
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  T.translation() = c2c::draw_vector(u, rng);
  return T;
}

void move(c2c::PointCloud& cloud, const Pose& T) {
  for (V& p : cloud.positions) p = T * p;
  for (V& n : cloud.normals) n = T.linear() * n;
  if (cloud.sensor_origin) cloud.sensor_origin = T * *cloud.sensor_origin;
}

struct Outcome {
  bool correct = false, ambiguous = false;
  double deg = 0, trans = 0, seconds = 0;
  std::string found;             // the top-1 model's path
  Pose pose = Pose::Identity();  // its pose (model -> scan)
};

// A query's seed, from its model, scale and view alone (FNV-1a of "NAME@SCALE/VIEW"): any
// --models or --scales list gives the query the scan and pose of the full run.
std::uint64_t query_seed(const std::string& name, double scale, int view) {
  std::ostringstream key;
  key << name << "@" << scale << "/" << view;
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : key.str()) h = (h ^ c) * 1099511628211ull;
  return h;
}

#ifdef C2C_BENCH_WITH_OPEN3D
namespace reg = open3d::pipelines::registration;

// A model as the FPFH + RANSAC peer holds it, computed once before the queries: the index's
// surface sample (spacing `voxel`) with its normals, and its FPFH features.
struct PeerModel {
  std::string path;
  double voxel = 0;
  std::shared_ptr<open3d::geometry::PointCloud> cloud;
  std::shared_ptr<reg::Feature> fpfh;
};

open3d::geometry::KDTreeSearchParamHybrid fpfh_search(double voxel) { return {5 * voxel, 100}; }

PeerModel peer_model(const c2c::retrieve::IndexedModel& m) {
  PeerModel p{m.path, std::sqrt(m.area / double(m.samples.size())),
              std::make_shared<open3d::geometry::PointCloud>(), nullptr};
  for (std::size_t i = 0; i < m.samples.size(); ++i) {
    p.cloud->points_.push_back(m.samples[i].cast<double>());
    p.cloud->normals_.push_back(m.sample_normals[i].cast<double>());
  }
  p.fpfh = reg::ComputeFPFHFeature(*p.cloud, fpfh_search(p.voxel));
  return p;
}

// The query side of one model: the scan downsampled to the model's spacing and its FPFH, RANSAC
// global registration of the model onto it, then point-to-plane ICP; returns the pose (model ->
// scan) and the harmonic mean of the two overlaps.
std::pair<Pose, double> fpfh_ransac(const PeerModel& m, const open3d::geometry::PointCloud& scan) {
  const auto target = scan.VoxelDownSample(m.voxel);
  const auto ft = reg::ComputeFPFHFeature(*target, fpfh_search(m.voxel));
  const reg::CorrespondenceCheckerBasedOnEdgeLength edge(0.9);
  const reg::CorrespondenceCheckerBasedOnDistance dist(1.5 * m.voxel);
  auto r = reg::RegistrationRANSACBasedOnFeatureMatching(
      *m.cloud, *target, *m.fpfh, *ft, true, 1.5 * m.voxel,
      reg::TransformationEstimationPointToPoint(false), 3, {edge, dist},
      reg::RANSACConvergenceCriteria(100000, 0.999));
  r = reg::RegistrationICP(*m.cloud, *target, 1.5 * m.voxel, r.transformation_,
                           reg::TransformationEstimationPointToPlane());
  const auto back =
      reg::EvaluateRegistration(*target, *m.cloud, 1.5 * m.voxel, r.transformation_.inverse());
  const double a = r.fitness_, b = back.fitness_;
  Pose T = Pose::Identity();
  T.matrix() = r.transformation_;
  return {T, a + b > 0 ? 2 * a * b / (a + b) : 0};
}

// Every model against the scan, the best overlap kept; the time is the query's alone.
Outcome search_peer(const std::vector<PeerModel>& models, const c2c::PointCloud& scan) {
  open3d::geometry::PointCloud pc;
  pc.points_ = scan.positions;
  pc.normals_ = scan.normals;
  const auto t0 = std::chrono::steady_clock::now();
  double best = -1;
  Outcome o;
  for (const PeerModel& m : models) {
    const auto [T, score] = fpfh_ransac(m, pc);
    if (score > best) best = score, o.pose = T, o.found = m.path;
  }
  o.seconds = since(t0);
  return o;
}
#endif

struct Options {
  std::vector<double> scales{1.0, 0.8, 1.25};
  std::vector<std::string> names;
  int views = 3, baseline_queries = 28;
  bool detail = false;
};

Options parse_options(int argc, char** argv) {
  Options o;
  auto list = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
    return out;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--scales") {
      o.scales.clear();
      for (const auto& x : list(next())) o.scales.push_back(std::stod(x));
    } else if (a == "--models") {
      o.names = list(next());
    } else if (a == "--views") {
      o.views = std::stoi(next());
    } else if (a == "--baseline-queries") {
      o.baseline_queries = std::stoi(next());
    } else if (a == "--detail") {
      o.detail = true;
    }
  }
  if (o.names.empty())
    for (const auto& m : c2c::synth::model_library()) o.names.push_back(m.name);
  return o;
}

struct Entry {
  std::string name;
  double scale;
  c2c::Shape shape;
  std::string path;
};

// The library: every part at every scale, as STEP files in `dir`.
std::vector<Entry> write_library(const Options& o, const std::filesystem::path& dir) {
  std::vector<Entry> library;
  for (const auto& n : o.names)
    for (double s : o.scales) {
      std::ostringstream file;
      file << n << "@" << s << ".step";
      Entry e{n, s, c2c::scaled_shape(c2c::synth::build_model(n), s), (dir / file.str()).string()};
      c2c::write_shape(e.path, e.shape);
      library.push_back(std::move(e));
    }
  return library;
}

// cloud2cad's query: the segmentation (its time added to `seg_s`), then the search (the query
// time).
Outcome search_ours(const c2c::retrieve::ModelIndex& index, const c2c::PointCloud& scan,
                    std::vector<double>& seg_s) {
  auto t0 = std::chrono::steady_clock::now();
  c2c::ConvertOptions co;
  co.solid = false;
  const c2c::ConvertResult r = c2c::convert_scan(scan, co);
  const c2c::retrieve::Query q = c2c::retrieve::make_query(
      scan.positions, r.normals, r.segmentation.labels, r.label_surfaces(), r.stats.spacing,
      r.stats.noise, scan.scanner_position());
  seg_s.push_back(since(t0));
  t0 = std::chrono::steady_clock::now();
  const c2c::retrieve::SearchResult found = c2c::retrieve::search(index, q);
  Outcome o;
  o.seconds = since(t0);
  if (!found.results.empty()) {
    o.found = found.results.front().path;
    o.pose = found.results.front().pose;
    o.ambiguous = found.results.front().ambiguous;
  }
  return o;
}

void summary(const std::string& who, const std::vector<Outcome>& out) {
  int correct = 0, ambiguous = 0, good_pose = 0;
  std::vector<double> deg, trans, secs;
  for (const Outcome& o : out) {
    secs.push_back(o.seconds);
    if (!o.correct) continue;
    ++correct;
    ambiguous += o.ambiguous;
    deg.push_back(o.deg);
    trans.push_back(100 * o.trans);
    good_pose += o.deg < 1 && o.trans < 0.005;
  }
  std::cout << who << ": " << out.size() << " queries, top-1 "
            << 100.0 * correct / std::max<std::size_t>(1, out.size())
            << "%; of the correct, rotation error median " << median(deg) << " deg (p95 "
            << percentile(deg, 0.95) << "), translation error median " << median(trans) << "% (p95 "
            << percentile(trans, 0.95) << "%), " << 100.0 * good_pose / std::max(1, correct)
            << "% within 1 deg and 0.5%, " << ambiguous << " flagged ambiguous; query time median "
            << median(secs) << " s (max " << percentile(secs, 1.0) << " s)\n";
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_options(argc, argv);
  const auto dir =
      std::filesystem::temp_directory_path() / ("c2c-retrieve-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<Entry> library = write_library(opt, dir);
  auto t0 = std::chrono::steady_clock::now();
  c2c::retrieve::ModelIndex index;
  c2c::retrieve::update_index(index, dir);
  const double index_s = since(t0);
  t0 = std::chrono::steady_clock::now();
  c2c::retrieve::ModelIndex again = index;
  const auto incremental = c2c::retrieve::update_index(again, dir);
  const double reindex_s = since(t0);
  std::map<std::string, const c2c::retrieve::IndexedModel*> by_path;
  for (const auto& m : index.models) by_path[m.path] = &m;
  std::cout << "library: " << library.size() << " models (" << opt.names.size() << " parts x "
            << opt.scales.size() << " scales); indexing " << std::fixed << std::setprecision(3)
            << index_s / library.size() << " s per model; re-indexing unchanged: " << reindex_s
            << " s (" << incremental.unchanged << " unchanged)\n";
#ifdef C2C_BENCH_WITH_OPEN3D
  t0 = std::chrono::steady_clock::now();
  std::vector<PeerModel> peer_models;
  if (opt.baseline_queries > 0)
    for (const auto& m : index.models) peer_models.push_back(peer_model(m));
  std::cout << "FPFH + RANSAC: the models' samples, normals and FPFH features computed once "
               "before the queries, not in their time: "
            << since(t0) << " s for " << peer_models.size() << " models\n";
#endif

  std::vector<Outcome> ours, theirs;
  std::vector<double> seg_s;
  auto judge = [](Outcome& o, const Pose& truth, const c2c::retrieve::IndexedModel& m,
                  const Symmetry& sym) {
    o.correct = o.found == m.path;
    if (o.correct) std::tie(o.deg, o.trans) = pose_error(o.pose, truth, m, sym);
  };
  auto shown = [&](const std::string& path) {
    return path.empty() ? std::string("-") : path.substr(dir.string().size() + 1);
  };
  const auto all_views = c2c::synth::turntable_views(opt.views);
  for (const Entry& e : library) {
    const c2c::retrieve::IndexedModel& truth_model =
        *by_path.at(std::filesystem::absolute(e.path).lexically_normal().string());
    const Symmetry sym = symmetries(truth_model, e.shape);
    for (int v = 0; v < opt.views; ++v) {
      std::mt19937_64 rng(query_seed(e.name, e.scale, v));
      c2c::synth::ScannerOptions so;
      so.range_noise = 0.002;
      so.seed = rng();
      c2c::synth::ModelScan scan = c2c::synth::scan_model(e.shape, {all_views[v]}, so);
      const Pose truth = random_pose(rng, truth_model.diagonal);
      move(scan.cloud, truth);
      Outcome o = search_ours(index, scan.cloud, seg_s);
      judge(o, truth, truth_model, sym);
      ours.push_back(o);
      if (opt.detail)
        std::cout << std::setw(22) << e.name << " @" << e.scale << " view " << v << ": "
                  << (o.correct ? "ok " : "MISS ") << shown(o.found) << " rot " << o.deg
                  << " trans " << 100 * o.trans << "% " << (o.ambiguous ? "ambiguous " : "")
                  << o.seconds << " s\n";
#ifdef C2C_BENCH_WITH_OPEN3D
      if (v == 0 && e.scale == opt.scales.front() &&
          static_cast<int>(theirs.size()) < opt.baseline_queries) {
        Outcome b = search_peer(peer_models, scan.cloud);
        judge(b, truth, truth_model, sym);
        theirs.push_back(b);
        if (opt.detail)
          std::cout << "    FPFH+RANSAC: " << (b.correct ? "ok " : "MISS ") << shown(b.found)
                    << " rot " << b.deg << " " << b.seconds << " s\n";
      }
#endif
    }
  }
  std::cout << "segmentation per query: median " << median(seg_s) << " s\n";
  summary("cloud2cad", ours);
#ifdef C2C_BENCH_WITH_OPEN3D
  summary(
      "FPFH + RANSAC (Open3D), first view of each part at the first scale; query time: the "
      "scan's features, registration and ICP against every model",
      theirs);
#else
  std::cout << "Open3D not found: no FPFH + RANSAC column\n";
#endif
  std::filesystem::remove_all(dir);
}
