// Segmentation by surface fitting: the whole scan, or a subsample of a large one whose labels are
// carried to every point (the stages are in the segmenter's files), segmented again with the
// noise its faces show where that is clearly more than the scan's local estimate, and with twice
// that where the faces still show it (each doubling judged first on a subsample).
#include "c2c/segment/segmentation.h"

#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "segmenter.h"

namespace c2c {

using segment_detail::derive_tolerances;
using segment_detail::kToleranceSigmas;
using segment_detail::Segmenter;
using segment_detail::Tolerances;

namespace {

// Faces that show over this many times the local noise estimate: a scan whose errors are
// shared by neighbouring points.
constexpr double kShowsMore = 1.1;
constexpr int kMorePasses = 3;               // segmentations after the first, at most
constexpr int kCoarserProbes = 3;            // noise doublings tried after the passes, at most
constexpr std::size_t kProbePoints = 15000;  // a doubling is first tried on a subsample of this

double graph_degree(const Neighborhoods& graph) {
  return graph.size() ? double(graph.ids.size()) / double(graph.size()) : 12.0;
}

// The sigma of a Gaussian whose absolute values, cut off at `band`, have median `m`:
// erf(m / (s sqrt 2)) = erf(band / (s sqrt 2)) / 2, solved by bisection; capped at `band`.
double truncated_sigma(double m, double band) {
  auto f = [&](double s) {
    return std::erf(m / (s * std::sqrt(2.0))) - 0.5 * std::erf(band / (s * std::sqrt(2.0)));
  };
  double lo = 1e-9 * band, hi = band;
  if (f(hi) > 0) return hi;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The noise the faces show: per face with an analytic surface, the sigma of its residuals (a
// Gaussian cut off at the tolerance, from their median absolute value); the point-weighted median
// over faces. A B-spline's poles absorb part of the noise, so its residuals would understate it.
double shown_noise(const Segmentation& s, double band) {
  std::vector<std::pair<double, std::size_t>> per_face;
  std::size_t total = 0;
  std::vector<double> r;
  for (const SegmentFace& f : s.faces) {
    if (!f.surface || kind_of(*f.surface) == SurfaceKind::kBSpline || f.points.size() < 30)
      continue;
    r.clear();
    for (PointId i : f.points) r.push_back(std::abs(s.residuals[i]));
    auto mid = r.begin() + std::ptrdiff_t(r.size() / 2);
    std::nth_element(r.begin(), mid, r.end());
    per_face.push_back({truncated_sigma(*mid, band), f.points.size()});
    total += f.points.size();
  }
  // A scan most of whose points no surface explains is not one of surfaces under correlated
  // noise: the few faces found in it say nothing about the noise.
  if (per_face.empty() || total * 2 < s.labels.size()) return 0;
  std::sort(per_face.begin(), per_face.end());
  std::size_t acc = 0;
  for (const auto& [sigma, n] : per_face)
    if ((acc += n) * 2 >= total) return sigma;
  return per_face.back().first;
}

// The tolerances of a segmentation with `stats`' noise, of a scan whose random error alone is
// `random_noise`.
Tolerances tolerances(std::size_t n, const Neighborhoods& graph, const ScanStats& stats,
                      double random_noise, const SegmentOptions& options) {
  Tolerances t = derive_tolerances(n, stats.spacing, graph_degree(graph), stats, options);
  t.random_noise = std::min(t.random_noise, random_noise);
  return t;
}

struct Subsample {
  CoarseGraph coarse;  // its points, their cells and graph
  Segmentation seg;    // of the subsample's points
};

// An even subsample, one point in about `stride` (CoarseGraph), segmented with the scan's own
// distance, angle and noise (`fine`), with its sizes (seed patches, the smallest face, border
// rings) in its own points.
Subsample segment_subsample(const PointCloud& cloud, const Neighborhoods& graph,
                            const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
                            const Tolerances& fine, const SegmentOptions& options,
                            std::size_t stride, const ProgressFn& progress) {
  const std::size_t n = cloud.size();
  Subsample out{coarsen(graph, stride), {}};
  const CoarseGraph& coarse = out.coarse;
  const std::size_t m = coarse.points.size();
  PointCloud sub;
  std::vector<Eigen::Vector3d> sub_normals;
  sub.positions.reserve(m);
  sub_normals.reserve(m);
  for (PointId i : coarse.points) {
    sub.positions.push_back(cloud.positions[i]);
    sub_normals.push_back(normals[i]);
    if (cloud.has_colors()) sub.colors.push_back(cloud.colors[i]);
  }
  SegmentOptions sub_options = options;
  if (options.min_face_points)
    sub_options.min_face_points = std::max<std::size_t>(10, *options.min_face_points * m / n);
  const double sub_degree = m ? double(coarse.graph.ids.size()) / double(m) : 12.0;
  Tolerances t = derive_tolerances(m, stats.spacing * std::sqrt(double(n) / double(m)), sub_degree,
                                   stats, sub_options);
  t.eps = fine.eps;
  t.cos_max = fine.cos_max;
  t.noise = fine.noise;
  t.random_noise = fine.random_noise;
  out.seg = Segmenter(sub, coarse.graph, sub_normals, t, sub_options).run(progress);
  return out;
}

// One segmentation with `stats`' noise, of a scan whose random error alone is `random_noise`:
// of every point, or of a subsample whose labels are then settled on every point.
Segmentation segment_once(const PointCloud& cloud, const Neighborhoods& graph,
                          const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
                          double random_noise, const SegmentOptions& options,
                          const ProgressFn& progress) {
  const std::size_t n = cloud.size();
  const Tolerances fine = tolerances(n, graph, stats, random_noise, options);
  if (!options.coarse_points || n <= 2 * options.coarse_points)
    return Segmenter(cloud, graph, normals, fine, options).run(progress);
  const Subsample sub =
      segment_subsample(cloud, graph, normals, stats, fine, options,
                        (n + options.coarse_points - 1) / options.coarse_points, progress);
  return Segmenter(cloud, graph, normals, fine, options).refine_from(sub.seg, sub.coarse.cell);
}

// The cone and torus faces of `s`, segmented at `stats`' noise, that a cylinder explains within
// the systematic error made cylinders (Segmenter::unbend).
void unbend(Segmentation& s, const PointCloud& cloud, const Neighborhoods& graph,
            const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
            double random_noise, SegmentOptions options) {
  options.use_color = false;  // it reads no colour: none to smooth
  const Tolerances t = tolerances(cloud.size(), graph, stats, random_noise, options);
  Segmenter(cloud, graph, normals, t, options).unbend(s);
}

}  // namespace

void set_face_errors(SegmentFace& face, const std::vector<double>& residuals) {
  double sum = 0;
  face.max_error = 0;
  for (PointId i : face.points) {
    sum += residuals[i] * residuals[i];
    face.max_error = std::max(face.max_error, std::abs(residuals[i]));
  }
  face.rms = face.points.empty() ? 0 : std::sqrt(sum / double(face.points.size()));
}

std::size_t default_min_face_points(std::size_t n) { return std::max<std::size_t>(30, n / 2000); }

Segmentation segment_by_fitting(const PointCloud& cloud, const Neighborhoods& graph,
                                const std::vector<Eigen::Vector3d>& normals, const ScanStats& stats,
                                const SegmentOptions& options, const ProgressFn& progress) {
  const Deadline deadline = Deadline::limit(options.time_limit_s);
  // The random error alone: ideal scans' faces show up to kShowsMore times the local estimate.
  const double random_noise = kShowsMore * stats.noise;
  Segmentation s = segment_once(cloud, graph, normals, stats, random_noise, options, progress);
  s.noise = stats.noise;
  s.noise_rule = "the local estimate: a quadratic's residuals over each point's neighbours";
  if (options.tolerance) {
    s.noise_rule += " (the distance tolerance was given: no more passes)";
    unbend(s, cloud, graph, normals, stats, random_noise, options);
    return s;
  }
  // Errors that neighbouring points share (a depth camera matches blocks of pixels, and its
  // disparities come in steps) hide from ScanStats::noise, whose fit over a few dozen neighbours
  // follows them; the faces show them. Where the faces show clearly more noise than they were
  // segmented with, the scan is segmented again with the noise they showed. Each pass's faces,
  // cut off at its tolerance, show at most a few times its noise, so the passes go on while the
  // faces show clearly more, and less so each time; noise growing faster than in the pass
  // before is not converging (clutter, mixed pixels: the mug scene), and the last pass stands,
  // as it does when a pass runs out of time. Ideal scans show 0.95-1.07 times the local
  // estimate and stop at once (but where that estimate reads low: a 6-mm plate, 1.19).
  ScanStats current = stats;
  // The scan segmented again with `noise`, or nothing when that runs out of time.
  auto segment_with = [&](double noise) -> std::optional<Segmentation> {
    ScanStats wider = current;
    wider.noise = noise;
    SegmentOptions rest = options;
    rest.time_limit_s = deadline.option_left(0.1);
    Segmentation again = segment_once(cloud, graph, normals, wider, random_noise, rest, progress);
    if (deadline.passed()) return std::nullopt;
    again.noise = noise;
    return again;
  };
  auto tolerance_at = [&](double noise) {
    ScanStats at = current;
    at.noise = noise;
    return tolerances(cloud.size(), graph, at, random_noise, options).eps;
  };
  double last_ratio = std::numeric_limits<double>::infinity();
  int passes = 0, doublings = 0;
  for (int pass = 0; pass < kMorePasses && !deadline.passed(); ++pass) {
    const double eps = tolerance_at(current.noise);
    if (eps > kToleranceSigmas * current.noise) break;  // a tolerance of spacing, not of noise
    const double ratio = shown_noise(s, eps) / current.noise;
    if (!(ratio > kShowsMore) || !(ratio < last_ratio)) break;
    last_ratio = ratio;
    std::optional<Segmentation> again = segment_with(current.noise * ratio);
    if (!again) break;
    s = std::move(*again);
    current.noise = s.noise;
    ++passes;
  }
  // The passes stop at the first noise the faces show no more than, but an error that is
  // correlated over the size of a face (a depth camera's warp, dented cardboard) has a lower fixed
  // point: fragments whose curved surfaces follow the warp, each within the noise of the pass.
  // Where the passes found shared error, twice their noise is tried: a scan whose faces at that
  // noise still show it (within kShowsMore), with fewer faces, has that error at the scale of its
  // faces, and the doubling goes on from there. Passes that stopped because the faces showed more
  // excess, not less, are no exception: faces that grow over a warp show more of it (the block
  // under a 4-sigma warp, seed 1). On scans without such error the faces show 0.49-0.81 of twice
  // their noise (measured on nine library and ABC scans), so they keep the passes' result.
  const bool shared_error = current.noise > stats.noise;
  auto shows = [&](const Segmentation& seg, double noise) {
    return shown_noise(seg, tolerance_at(noise)) * kShowsMore >= noise;
  };
  // Most doublings are not kept, and an even subsample of kProbePoints (at most coarse_points)
  // tells which at a fraction of the time (its faces show the noise as all the points' do); those
  // it keeps are tried on every point. With coarse_points 0 (segment every point) there is none.
  const std::size_t n = cloud.size();
  const std::size_t probe_points = std::min(kProbePoints, options.coarse_points);
  for (int probe = 0; shared_error && probe < kCoarserProbes && !deadline.passed(); ++probe) {
    const double doubled = 2 * current.noise;
    if (probe_points && n > 2 * probe_points) {
      ScanStats at = current;
      at.noise = doubled;
      SegmentOptions rest = options;
      rest.time_limit_s = deadline.option_left(0.1);
      const Subsample sub =
          segment_subsample(cloud, graph, normals, at, tolerances(n, graph, at, random_noise, rest),
                            rest, (n + probe_points - 1) / probe_points, nullptr);
      if (deadline.passed() || !shows(sub.seg, doubled)) break;
    }
    std::optional<Segmentation> coarser = segment_with(doubled);
    if (!coarser || !shows(*coarser, doubled) || coarser->faces.size() >= s.faces.size()) break;
    s = std::move(*coarser);
    current.noise = doubled;
    ++doublings;
  }
  unbend(s, cloud, graph, normals, current, random_noise, options);
  auto times = [&](double x) {
    std::ostringstream o;
    o << std::setprecision(3) << x << " times the local estimate";
    return o.str();
  };
  auto count = [](int n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
  };
  if (doublings)
    s.noise_rule = times(current.noise / stats.noise) + ": what the faces showed after " +
                   count(passes, "pass", "passes") + ", doubled " +
                   count(doublings, "time", "times") +
                   " while the faces still showed it (an error shared over whole faces)";
  else if (passes)
    s.noise_rule = times(current.noise / stats.noise) + ": what the faces showed after " +
                   count(passes, "pass", "passes") + " (an error neighbouring points share)";
  return s;
}

}  // namespace c2c
