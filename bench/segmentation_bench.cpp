// Segmentation benchmark on synthetic scans of the model library with ground truth: cloud2cad
// against CGAL's Efficient RANSAC (Schnabel et al. 2007: planes, spheres, cylinders, cones,
// tori), both given the same scans' positions only, so that each estimates its own normals as on
// a real scan. Prints the peer's setting per scan setting, then per scan setting mean IoU, type
// accuracy, coverage, segments per group and seconds per scan, then the speed on one large scan.
//
//   segmentation_bench [--points N] [--models a,b,...] [--systems 01234]
//                      [--settings uniform:0.002,3view:0,kinect:0.004] [--no-speed]
//                      [--speed-points N] [--peer-normals pca|jet-mst] [--no-sweep]
//                      [--peer-sweep-models N]
//
// Systems (--systems: the digits of those to run, rows in that order; default 01234):
//   0 cloud2cad, as `convert` runs it up to the segmentation (no snapping or solid);
//   1 CGAL: its normals (below), then Efficient RANSAC with every shape factory;
//   2 CGAL without the torus factory;
//   3 a bound, not a system: each point labelled with its nearest true face (no kinect rows);
//   4 CGAL's Efficient RANSAC on cloud2cad's normals (ConvertResult::normals), detection alone.
// The speed section runs those of 0, 1 and 4 that are selected. Seconds are normals, orientation
// and detection (cloud2cad: neighbourhoods, normals and segmentation); the ratio column divides
// them by cloud2cad's in the same setting.
//
// Settings: sampling, and noise sigma as a fraction of the bbox diagonal d: uniform sampling,
// three views of the ideal scanner, or one view of the depth-camera sensor model
// (synth/virtual_scanner.h) with the part on a table, whose top is one more true face; by default
// uniform and 3view at 0, 0.002 and 0.01 and kinect at 0.004. Every scan's figures go to stderr.
// cloud2cad segments scans of over 2 x SegmentOptions::coarse_points (60k) points on a subsample;
// its setting cell says on how many scans it did.
//
// Seeds: the model at position i of c2c::synth::model_library() (new models go at its end) is
// scanned with seed 1 + i in every setting, whatever --models lists and in whichever order, so a
// subset gives each model the scan of the full run (and the full run the scans of earlier runs);
// the bound's dense sample has seed 1000 + i, the sweep's scans 5000 + i. CGAL's default random,
// which Efficient RANSAC draws from, is reseeded with the scan's seed before each detection, so the
// peer's result on a scan does not depend on what ran before it.
//
// What the peer gets. Normals: PCA over the k nearest neighbours (CGAL::pca_estimate_normals),
// not oriented, since Efficient RANSAC compares normals up to sign; --peer-normals jet-mst gives
// it jet normals and MST orientation over k instead (the pipeline of earlier runs). Efficient
// RANSAC: probability 0.05, min_points 0.5% of the points (at least 10), and per scan setting the
// combination with the best mean IoU (the first of equals) in a grid of 24:
//   epsilon {2, 3, 4.5} sigma', where sigma' = max(noise, 0.001) d (the depth camera's noise is
//     its sigma at the part's centre; at noise 0 the only error is the fits' own: epsilon 0.002 to
//     0.0045 d); cluster_epsilon {0.01, 0.02} d; normal_threshold {0.8, 0.9}; k {12, 24};
// tried with every shape factory on scans (seeds of their own) of N of the run's M models
// (--peer-sweep-models, default 6): in library order, those at positions floor((j + 1/2) M / N),
// j < N. --no-sweep (or --peer-sweep-models 0): epsilon 3 sigma', cluster_epsilon 0.015 d,
// normal_threshold 0.85, k 18 (at noise 0.2% with jet-mst, the setting of earlier runs). A first
// table gives each scan setting's choice with the grid's best and worst mean IoU; the rows repeat
// it. Systems 2 and 4 get system 1's setting (4 has no use for k).
//
// Speed: one scan of the flange (uniform, noise 0.2%, --speed-points, default 1M), the systems in
// turn three times, medians of each stage: cloud2cad as by default (on a subsample when the scan
// is that large: the table says so) and at full resolution (coarse_points = 0); CGAL with PCA
// normals and with jet normals + MST orientation; Efficient RANSAC on cloud2cad's normals. The
// peer has the setting kept for uniform:0.002 (swept for it when --settings leaves it out); the
// last line divides the --peer-normals pipeline's seconds by cloud2cad's, as by default and at
// full resolution.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "c2c/eval/segmentation_metrics.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/pipeline/convert.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/virtual_scanner.h"
#include "cgal_peer.h"

namespace {

using namespace c2c::bench;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// cloud2cad from positions only, as `convert` runs it up to the segmentation (neighbourhoods,
// scan statistics, PCA normals oriented by MST, segmentation; then only the faces' trimmed
// patches, no snapping or solid), with SegmentOptions::coarse_points = `coarse_points`.
Timed run_c2c(const std::vector<V>& positions, std::size_t coarse_points) {
  Timed out;
  c2c::PointCloud cloud;
  cloud.positions = positions;
  c2c::ConvertOptions options;
  options.snap = false;
  options.solid = false;
  options.segment.coarse_points = coarse_points;
  const c2c::ConvertResult r = c2c::convert_scan(cloud, options);
  for (const auto& [stage, s] : r.timings) {
    if (stage == "neighbourhoods") out.normals_s += s;
    if (stage == "normals") out.orient_s += s;
    if (stage == "segmentation") out.detect_s += s;
  }
  out.labels.labels = r.segmentation.labels;
  out.normals = r.normals;
  for (std::size_t f = 0; f < r.segmentation.faces.size(); ++f)
    out.labels.surfaces[int(f)] = r.segmentation.faces[f].surface;
  return out;
}

const std::size_t kCoarsePoints = c2c::SegmentOptions{}.coarse_points;

bool coarsens(std::size_t points) { return kCoarsePoints && points > 2 * kCoarsePoints; }

// A bound, not a system: each point labelled with the true face nearest to it (the face of the
// nearest point of a noise-free sample ten times as dense), with the true surfaces. Under
// isotropic noise no segmentation can place points much better; where faces lie within a few
// noise sigmas of each other (a 6-mm plate at 1% of a 150-mm diagonal) it shows what is left.
c2c::eval::Labelled nearest_true_face(const c2c::Shape& model, const c2c::synth::ModelScan& scan,
                                      std::uint64_t seed) {
  const auto dense =
      c2c::synth::sample_model(model, {.points = 10 * scan.cloud.size(), .noise = 0, .seed = seed});
  const c2c::KnnIndex index(dense.cloud.positions);
  c2c::eval::Labelled out;
  out.labels.resize(scan.cloud.size());
  std::vector<c2c::Neighbor> nn;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    index.nearest(scan.cloud.positions[i], 1, nn);
    out.labels[i] = dense.truth.group[nn[0].id];
  }
  for (const auto& f : scan.truth.faces) out.surfaces[f.group] = f.surface;
  return out;
}

c2c::eval::SegmentationMetrics score(const c2c::synth::ModelScan& scan,
                                     const c2c::eval::Labelled& labels) {
  c2c::eval::Labelled truth;
  truth.labels = scan.truth.group;
  for (const auto& f : scan.truth.faces) {
    truth.surfaces[f.group] = f.surface;
    if (!f.surface) truth.free_form.insert(f.group);  // a B-spline face of the model
  }
  return c2c::eval::evaluate_segmentation(truth, labels, scan.truth.diagonal);
}

struct ScanSetting {
  std::string kind;  // uniform, 3view or kinect
  double noise = 0;  // sigma, as a fraction of the diagonal

  std::string title() const {
    const std::map<std::string, std::string> titles = {
        {"uniform", "uniform"}, {"3view", "3-view scanner"}, {"kinect", "depth camera on a table"}};
    std::ostringstream s;
    s << titles.at(kind) << ", noise " << noise * 100 << "%";
    return s.str();
  }
  auto key() const { return std::make_pair(kind, noise); }
};

// About `points` returns: the ideal scanner's three views hit with about 40% of their rays, the
// depth camera's one view (the table fills what the part does not) with about 80%.
c2c::synth::ModelScan make_scan(const c2c::Shape& model, const ScanSetting& setting,
                                std::size_t points, std::uint64_t seed) {
  const double noise = setting.noise;
  if (setting.kind == "uniform")
    return c2c::synth::sample_model(model, {.points = points, .noise = noise, .seed = seed});
  const bool camera = setting.kind == "kinect";
  const int res = static_cast<int>(std::sqrt(double(points) / (camera ? 0.8 : 3 * 0.4)));
  return c2c::synth::scan_model(
      model, c2c::synth::turntable_views(camera ? 1 : 3),
      {.width = res,
       .height = res,
       .range_noise = noise,
       .sensor = camera ? c2c::synth::SensorModel::kDepthCamera : c2c::synth::SensorModel::kIdeal,
       .table = camera,
       .seed = seed});
}

// Seeds (see the header): offsets to the model's position in the library.
constexpr std::uint64_t kScanSeed = 1, kDenseSeed = 1000, kSweepSeed = 5000;

// The model's position in c2c::synth::model_library(), or nullopt for another name.
std::optional<std::size_t> library_index(const std::string& name) {
  const auto& lib = c2c::synth::model_library();
  for (std::size_t i = 0; i < lib.size(); ++i)
    if (lib[i].name == name) return i;
  return std::nullopt;
}

struct Options {
  std::size_t points = 100000, speed_points = 1000000;
  std::vector<std::string> models;  // library names
  std::vector<int> systems = {0, 1, 2, 3, 4};
  std::vector<ScanSetting> settings;
  bool speed = true;
  std::size_t sweep_models = 6;  // 0: no sweep, the default setting
  PeerNormals peer_normals = PeerNormals::kPca;

  bool runs(int system) const {
    return std::find(systems.begin(), systems.end(), system) != systems.end();
  }
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

// The options, or nullopt after a message on stderr.
std::optional<Options> parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--no-speed") {
      o.speed = false;
    } else if (a == "--no-sweep") {
      o.sweep_models = 0;
    } else if (a == "--points") {
      o.points = std::stoul(next());
    } else if (a == "--speed-points") {
      o.speed_points = std::stoul(next());
    } else if (a == "--peer-sweep-models") {
      o.sweep_models = std::stoul(next());
    } else if (a == "--peer-normals") {
      const std::string n = next();
      if (n != "pca" && n != "jet-mst") {
        std::cerr << "--peer-normals: '" << n << "' is not pca or jet-mst\n";
        return std::nullopt;
      }
      o.peer_normals = n == "pca" ? PeerNormals::kPca : PeerNormals::kJetMst;
    } else if (a == "--systems") {
      o.systems.clear();
      for (char c : next()) {
        if (c < '0' || c > '4') {
          std::cerr << "--systems: '" << c << "' is not a system (0 to 4)\n";
          return std::nullopt;
        }
        o.systems.push_back(c - '0');
      }
    } else if (a == "--settings") {
      for (const std::string& item : split(next())) {
        const auto colon = item.find(':');
        const std::string kind = item.substr(0, colon);
        if ((kind != "uniform" && kind != "3view" && kind != "kinect") ||
            colon == std::string::npos) {
          std::cerr << "--settings: '" << item
                    << "' is not uniform:NOISE, 3view:NOISE or kinect:NOISE\n";
          return std::nullopt;
        }
        o.settings.push_back({kind, std::stod(item.substr(colon + 1))});
      }
    } else if (a == "--models") {
      o.models = split(next());
      for (const auto& m : o.models)
        if (!library_index(m)) {
          std::cerr << "--models: '" << m << "' is not in the model library\n";
          return std::nullopt;
        }
    } else {
      std::cerr << "unknown option " << a << "\n";
      return std::nullopt;
    }
  }
  if (o.models.empty())
    for (const auto& m : c2c::synth::model_library()) o.models.push_back(m.name);
  if (o.settings.empty()) {
    for (const char* kind : {"uniform", "3view"})
      for (double noise : {0.0, 0.002, 0.01}) o.settings.push_back({kind, noise});
    o.settings.push_back({"kinect", 0.004});
  }
  return o;
}

// The sweep's models: N of the run's, evenly through them in library order.
std::vector<std::string> sweep_subset(std::vector<std::string> models, std::size_t n) {
  std::sort(models.begin(), models.end(),
            [](const auto& a, const auto& b) { return *library_index(a) < *library_index(b); });
  models.erase(std::unique(models.begin(), models.end()), models.end());
  if (n >= models.size()) return models;
  std::vector<std::string> out;
  for (std::size_t j = 0; j < n; ++j) out.push_back(models[(2 * j + 1) * models.size() / (2 * n)]);
  return out;
}

struct PeerChoice {
  PeerSetting setting;
  double best = 0, worst = 0, seconds = 0;  // the grid's best and worst mean IoU; its time
  bool swept = false;
};

// The peer's setting for scans of `s`: the best of the grid on the sweep's models.
PeerChoice choose_peer(const Options& o, const ScanSetting& s,
                       const std::vector<std::string>& models) {
  if (models.empty()) return {.setting = default_setting(s.noise)};
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<PeerSetting> grid = sweep_grid(s.noise);
  std::vector<double> iou(grid.size(), 0);
  for (const auto& name : models) {
    const std::uint64_t seed = kSweepSeed + *library_index(name);
    const auto scan = make_scan(c2c::synth::build_model(name), s, o.points, seed);
    std::vector<Pwn> pts;
    Timed t;
    for (std::size_t g = 0; g < grid.size(); ++g) {
      if (g == 0 || grid[g].k != grid[g - 1].k) {
        pts = peer_points(scan.cloud.positions, nullptr);
        estimate_peer_normals(pts, o.peer_normals, grid[g].k, t);
      }
      detect(pts, scan.truth.diagonal, grid[g], true, unsigned(seed), t);
      const double e = score(scan, t.labels).mean_iou;
      iou[g] += e / double(models.size());
      std::cerr << "sweep " << name << " " << s.title() << " " << grid[g].describe(o.peer_normals)
                << ": IoU " << e << " " << t.detect_s << " s\n";
    }
  }
  const auto best = std::max_element(iou.begin(), iou.end());  // the first of equals
  return {.setting = grid[std::size_t(best - iou.begin())],
          .best = *best,
          .worst = *std::min_element(iou.begin(), iou.end()),
          .seconds = since(t0),
          .swept = true};
}

using PeerChoices = std::map<std::pair<std::string, double>, PeerChoice>;

const ScanSetting kSpeedSetting{"uniform", 0.002};

// Every setting's peer (and the speed section's), printed as a table.
PeerChoices choose_peers(const Options& o) {
  PeerChoices out;
  const bool quality = o.runs(1) || o.runs(2) || o.runs(4);
  std::vector<ScanSetting> settings = quality ? o.settings : std::vector<ScanSetting>{};
  if (o.speed && (o.runs(1) || o.runs(4))) settings.push_back(kSpeedSetting);
  if (settings.empty()) return out;
  const std::vector<std::string> models =
      o.sweep_models ? sweep_subset(o.models, o.sweep_models) : std::vector<std::string>{};
  std::cout << "The peer's setting per scan setting (" << normals_name(o.peer_normals) << "; ";
  if (models.empty()) {
    std::cout << "the default, --no-sweep):\n";
  } else {
    std::cout << "the best mean IoU of " << sweep_grid(0).size() << " on " << models.size()
              << " models:";
    for (const auto& m : models) std::cout << " " << m;
    std::cout << "):\n";
  }
  std::cout << "| scans | peer's setting | sweep mean IoU, best / worst | sweep seconds |\n"
               "|---|---|---|---|\n";
  for (const ScanSetting& s : settings) {
    if (out.count(s.key())) continue;
    const PeerChoice& c = out[s.key()] = choose_peer(o, s, models);
    std::cout << std::setprecision(3) << "| " << s.title() << " | " << c.setting.describe({})
              << ", k " << c.setting.k << " | ";
    if (c.swept)
      std::cout << c.best << " / " << c.worst << " | " << c.seconds << " |\n";
    else
      std::cout << "| |\n";
  }
  std::cout << std::endl;
  return out;
}

struct Sums {
  double iou = 0, type = 0, cov = 0, seg = 0, secs = 0;
  int coarse = 0;  // scans cloud2cad segmented on a subsample
};

const char* kSystemNames[] = {
    "cloud2cad", "CGAL Efficient RANSAC", "CGAL Efficient RANSAC without the torus factory",
    "bound: nearest true face", "CGAL Efficient RANSAC on cloud2cad's normals"};

// One system on one scan; `ours` is cloud2cad's result on it (systems 0 and 4 use it).
Timed run_system(int system, const Options& o, const c2c::Shape& model,
                 const c2c::synth::ModelScan& scan, std::size_t index, const PeerSetting& peer,
                 const Timed& ours) {
  if (system == 0) return ours;
  Timed r;
  if (system == 3) {
    r.labels = nearest_true_face(model, scan, kDenseSeed + index);
    return r;
  }
  const std::vector<V>* given = system == 4 ? &ours.normals : nullptr;
  return run_cgal(scan.cloud.positions, scan.truth.diagonal, peer, system != 2, o.peer_normals,
                  unsigned(kScanSeed + index), given);
}

// The rows of one scan setting: every selected system on every model's scan.
void setting_rows(const Options& o, const ScanSetting& s, const PeerSetting& peer) {
  std::map<int, Sums> sums;
  std::vector<int> systems;
  for (int system : o.systems)
    if (system != 3 || s.kind != "kinect") systems.push_back(system);  // no table in the bound
  double count = 0;
  for (const auto& name : o.models) {
    const std::size_t index = *library_index(name);
    const c2c::Shape model = c2c::synth::build_model(name);
    const auto scan = make_scan(model, s, o.points, kScanSeed + index);
    count += double(scan.cloud.size());
    Timed ours;
    if (o.runs(0) || o.runs(4)) ours = run_c2c(scan.cloud.positions, kCoarsePoints);
    for (int system : systems) {
      const Timed r = run_system(system, o, model, scan, index, peer, ours);
      const auto e = score(scan, r.labels);
      Sums& sum = sums[system];
      sum.iou += e.mean_iou;
      sum.type += e.type_accuracy;
      sum.cov += e.coverage;
      sum.seg += e.segments_per_group;
      sum.secs += r.total();
      sum.coarse += coarsens(scan.cloud.size());
      std::cerr << name << " " << s.title() << " " << kSystemNames[system] << ": IoU " << e.mean_iou
                << " type " << e.type_accuracy << " coverage " << e.coverage << " seg/group "
                << e.segments_per_group << " " << r.total() << " s\n";
    }
  }
  const double k = double(o.models.size());
  for (int system : systems) {
    const Sums& sum = sums[system];
    std::string setting;
    if (system == 0)
      setting = sum.coarse ? "segmented on a subsample: " + std::to_string(sum.coarse) + " of " +
                                 std::to_string(o.models.size()) + " scans"
                           : "full resolution";
    if (system == 1 || system == 2) setting = peer.describe(o.peer_normals);
    if (system == 4) setting = peer.describe({});
    std::cout << std::setprecision(3) << "| " << o.models.size() << " models, " << s.title() << ", "
              << std::lround(count / k / 1000) << "k points | " << kSystemNames[system] << " | "
              << setting << " | " << sum.iou / k << " | " << sum.type / k << " | " << sum.cov / k
              << " | " << sum.seg / k << " | " << sum.secs / k << " | ";
    if (sums.count(0) && sums[0].secs > 0) std::cout << sum.secs / sums[0].secs;
    std::cout << " |\n";
  }
  std::cout.flush();  // the rows so far survive a crash further on
}

// One system's stages over the speed runs.
struct StageTimes {
  explicit StageTimes(std::string name) : system(std::move(name)) {}

  std::string system;
  std::vector<double> normals, orient, detect, total;
  double iou = 0;

  void add(const Timed& t, const c2c::synth::ModelScan& scan) {
    normals.push_back(t.normals_s);
    orient.push_back(t.orient_s);
    detect.push_back(t.detect_s);
    total.push_back(t.total());
    iou = score(scan, t.labels).mean_iou;
  }
};

void print_speed(const std::vector<const StageTimes*>& rows) {
  std::cout << "| system | normals | orientation | detection | total | mean IoU |\n"
               "|---|---|---|---|---|---|\n";
  for (const StageTimes* r : rows)
    if (!r->total.empty())
      std::cout << "| " << r->system << " | " << median(r->normals) << " s | " << median(r->orient)
                << " s | " << median(r->detect) << " s | " << median(r->total) << " s | " << r->iou
                << " |\n";
}

// The peer's neighbourhood at the speed scan's density: the sweep ran at 100k points, and a
// denser scan needs more neighbours for normals as good at the same noise. k is doubled from the
// swept setting's while the IoU on this very scan improves by more than 0.005 (tuned on the scan
// it is measured on: the peer's best chance).
PeerSetting peer_at_density(const Options& o, const c2c::synth::ModelScan& big, PeerSetting peer,
                            std::string& tried) {
  double best = -1;
  PeerSetting chosen = peer;
  for (int k = peer.k; k <= 8 * peer.k; k *= 2) {
    peer.k = k;
    const Timed t =
        run_cgal(big.cloud.positions, big.truth.diagonal, peer, true, o.peer_normals, 7);
    const double iou = score(big, t.labels).mean_iou;
    std::ostringstream s;
    s << std::setprecision(3) << (tried.empty() ? "" : ", ") << "k " << k << ": " << iou;
    tried += s.str();
    if (iou <= best + 0.005) break;
    best = iou;
    chosen = peer;
  }
  return chosen;
}

// Speed on one large scan: the selected systems of 0, 1 and 4 in turn three times.
void speed_table(const Options& o, PeerSetting peer) {
  if (!o.runs(0) && !o.runs(1) && !o.runs(4)) return;
  const auto big = c2c::synth::sample_model(c2c::synth::build_model("flange"),
                                            {.points = o.speed_points, .noise = 0.002, .seed = 7});
  const auto& positions = big.cloud.positions;
  const double d = big.truth.diagonal;
  std::string tried;
  if (o.runs(1) || o.runs(4)) peer = peer_at_density(o, big, peer, tried);
  const bool coarse = coarsens(positions.size());
  std::ostringstream k;
  k << " (k " << peer.k << ")";
  StageTimes ours{coarse ? "cloud2cad as by default: segmented on a subsample of about " +
                               std::to_string(kCoarsePoints / 1000) +
                               "k points, the labels settled at full resolution"
                         : "cloud2cad"},
      full{"cloud2cad at full resolution (coarse_points 0)"},
      pca{std::string("CGAL, ") + normals_name(PeerNormals::kPca) + k.str()},
      jet{std::string("CGAL, ") + normals_name(PeerNormals::kJetMst) + k.str()},
      given{"CGAL Efficient RANSAC on cloud2cad's normals"};
  for (int run = 0; run < 3; ++run) {
    if (o.runs(0) || o.runs(4)) {
      const Timed c = run_c2c(positions, kCoarsePoints);
      if (o.runs(0)) ours.add(c, big);
      if (o.runs(0) && coarse) full.add(run_c2c(positions, 0), big);
      if (o.runs(4))
        given.add(run_cgal(positions, d, peer, true, o.peer_normals, 7, &c.normals), big);
    }
    if (o.runs(1)) {
      pca.add(run_cgal(positions, d, peer, true, PeerNormals::kPca, 7), big);
      jet.add(run_cgal(positions, d, peer, true, PeerNormals::kJetMst, 7), big);
    }
  }
  std::cout << std::setprecision(3) << "\n"
            << o.speed_points / 1000
            << "k-point scan (flange, uniform, noise 0.2%), positions to labels, medians of 3 "
               "runs in turn; the peer: "
            << peer.describe({}) << ", k " << peer.k << " (mean IoU by k on this scan: " << tried
            << ")\n";
  print_speed({&ours, &full, &pca, &jet, &given});
  std::cout << "(cloud2cad's normals column: neighbourhoods and scan statistics, with the PCA "
               "normals when one pass gives both; its orientation column: the rest of its "
               "normals)\n";
  if (!o.runs(0) || !o.runs(1)) return;
  const StageTimes& fair = o.peer_normals == PeerNormals::kPca ? pca : jet;
  const StageTimes& at_full = coarse ? full : ours;
  auto ratio = [](const std::vector<double>& a, const std::vector<double>& b) {
    return median(a) / median(b);
  };
  std::cout << "CGAL (" << normals_name(o.peer_normals) << ") / cloud2cad";
  if (coarse)
    std::cout << " as by default (segmented on the subsample): total "
              << ratio(fair.total, ours.total) << "x, detection " << ratio(fair.detect, ours.detect)
              << "x; / cloud2cad at full resolution";
  std::cout << ": total " << ratio(fair.total, at_full.total) << "x, detection "
            << ratio(fair.detect, at_full.detect) << "x";
  if (o.runs(4))
    std::cout << " (on cloud2cad's normals " << ratio(given.detect, at_full.detect) << "x)";
  std::cout << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Options> o = parse_options(argc, argv);
  if (!o) return 2;
  const PeerChoices peers = choose_peers(*o);
  std::cout << "| scans | system | setting | mean IoU | type accuracy | coverage | segments per "
               "group | seconds per scan | ratio of seconds |\n"
               "|---|---|---|---|---|---|---|---|---|\n";
  for (const ScanSetting& s : o->settings) {
    const auto peer = peers.find(s.key());
    setting_rows(*o, s, peer != peers.end() ? peer->second.setting : PeerSetting{});
  }
  if (o->speed) {
    const auto peer = peers.find(kSpeedSetting.key());
    speed_table(*o, peer != peers.end() ? peer->second.setting : PeerSetting{});
  }
  return 0;
}
