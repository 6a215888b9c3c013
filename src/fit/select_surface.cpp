#include "c2c/fit/select_surface.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "c2c/fit/quadric.h"

namespace c2c {

namespace {

std::vector<FitResult> algebraic_candidates(const FitInput& in, const SelectOptions& options) {
  std::vector<FitResult> out;
  auto wanted = [&options](SurfaceKind k) {
    return std::find(options.kinds.begin(), options.kinds.end(), k) != options.kinds.end();
  };
  if (wanted(SurfaceKind::kPlane))
    if (auto p = fit_plane(in.points)) out.push_back(std::move(*p));
  std::optional<Quadric> q;
  switch (options.method) {
    case FitMethod::kSeedSvd:
      q = fit_quadric_seed(in.points, QuadricBasis::kPratt);
      break;
    case FitMethod::kSeedSvdSimple:
      q = fit_quadric_seed(in.points, QuadricBasis::kSimple);
      break;
    default:
      q = fit_quadric_taubin(in.points);
      break;
  }
  if (q) {
    // One candidate per kind: the quadric's best reading of it.
    std::vector<FitResult> by_kind;
    for (const Surface& s : quadric_surfaces(*q, in.points)) {
      if (!wanted(kind_of(s))) continue;
      FitResult r = make_result(s, in.points);
      auto same = std::find_if(by_kind.begin(), by_kind.end(), [&](const FitResult& x) {
        return kind_of(x.surface) == kind_of(s);
      });
      if (same == by_kind.end())
        by_kind.push_back(std::move(r));
      else if (r.rms < same->rms)
        *same = std::move(r);
    }
    for (auto& r : by_kind) out.push_back(std::move(r));
  }
  std::sort(out.begin(), out.end(), [](const FitResult& a, const FitResult& b) {
    return kind_of(a.surface) < kind_of(b.surface);
  });
  return out;
}

}  // namespace

std::optional<std::string> degenerate_for(const Surface& s, double extent) {
  constexpr double kRadiusOverExtent = 10;
  constexpr double kDegree = std::numbers::pi / 180;
  auto flat = [&](const char* kind, double radius) -> std::optional<std::string> {
    if (radius <= kRadiusOverExtent * extent) return std::nullopt;
    return std::string(kind) + " radius " + std::to_string(radius) + " over " +
           std::to_string(int(kRadiusOverExtent)) + " times the points' extent " +
           std::to_string(extent);
  };
  if (const auto* p = std::get_if<Sphere>(&s)) return flat("sphere", p->radius);
  if (const auto* c = std::get_if<Cylinder>(&s)) return flat("cylinder", c->radius);
  if (const auto* c = std::get_if<Cone>(&s)) {
    if (c->half_angle < 1 * kDegree) return "cone half-angle under 1 degree (a cylinder)";
    if (c->half_angle > 80 * kDegree) return "cone half-angle over 80 degrees (a plane)";
  }
  if (const auto* t = std::get_if<Torus>(&s)) {
    if (t->minor_radius > t->major_radius)
      return std::string("torus tube radius over its major radius (a spindle)");
    if (auto tube = flat("torus tube", t->minor_radius)) return tube;
    return flat("torus major", t->major_radius);  // a cylinder bent by a few sigmas
  }
  return std::nullopt;
}

namespace {

// The winner on a subset, refined on every point from where the subset left it; a refinement that
// drifts into a degenerate surface (a cone past 80 degrees) is not kept when `hold` says so.
FitResult on_every_point(const FitResult& winner, std::span<const Eigen::Vector3d> points,
                         const SelectOptions& options, bool hold, double extent) {
  if (options.method != FitMethod::kGeometric) return make_result(winner.surface, points);
  auto refined = refine_geometric(winner.surface, points, options.geometric);
  if (!refined || (hold && degenerate_for(refined->surface, extent)))
    return make_result(winner.surface, points);
  return std::move(*refined);
}

}  // namespace

std::optional<Selection> select_surface(const FitInput& full, const SelectOptions& options) {
  // The subset the kinds are compared on.
  std::vector<Eigen::Vector3d> sub_points, sub_normals;
  FitInput in = full;
  const std::size_t total = full.points.size();
  if (total > options.selection_points && options.selection_points > 0) {
    for (std::size_t k = 0; k < options.selection_points; ++k) {
      const std::size_t i = k * total / options.selection_points;
      sub_points.push_back(full.points[i]);
      if (!full.normals.empty()) sub_normals.push_back(full.normals[i]);
    }
    in = FitInput{sub_points, sub_normals};
  }
  Selection sel;
  if (options.method == FitMethod::kGeometric) {
    // The kinds are fitted in parallel, cones and tori after the cylinder, which gives them
    // nested starts; the candidates stay in the order of the kinds.
    std::vector<SurfaceKind> kinds = options.kinds;
    std::sort(kinds.begin(), kinds.end());
    std::vector<std::optional<FitResult>> fits(kinds.size());
    std::optional<Cylinder> cylinder;
    auto fit_from = [&](std::size_t first, std::size_t last) {
      tbb::parallel_for(first, last, [&](std::size_t i) {
        std::vector<Surface> extra;
        if (cylinder) extra = nested_starts(*cylinder, kinds[i], in.points);
        fits[i] = fit_kind(kinds[i], in, options.geometric, extra);
      });
    };
    const auto nested = std::find_if(kinds.begin(), kinds.end(),
                                     [](SurfaceKind k) { return k > SurfaceKind::kCylinder; });
    const auto split = static_cast<std::size_t>(nested - kinds.begin());
    fit_from(0, split);
    for (std::size_t i = 0; i < split; ++i)
      if (kinds[i] == SurfaceKind::kCylinder && fits[i])
        cylinder = std::get<Cylinder>(fits[i]->surface);
    fit_from(split, kinds.size());
    for (auto& r : fits)
      if (r) sel.candidates.push_back(std::move(*r));
  } else {
    sel.candidates = algebraic_candidates(in, options);
  }
  if (sel.candidates.empty()) return std::nullopt;
  const double n = static_cast<double>(in.points.size());
  Eigen::Vector3d lo = in.points[0], hi = in.points[0];
  for (const auto& p : in.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double floor = 1e-9 * (hi - lo).norm();
  double sigma2 =
      options.noise ? *options.noise * *options.noise : std::numeric_limits<double>::infinity();
  if (!options.noise)
    for (const FitResult& r : sel.candidates) {
      const double p = parameter_count(kind_of(r.surface));
      if (n > p) sigma2 = std::min(sigma2, r.rms * r.rms * n / (n - p));
    }
  sigma2 = std::max(sigma2, floor * floor);
  std::size_t best = 0;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const FitResult& r = sel.candidates[i];
    double rss = r.rms * r.rms * n;
    if (options.truncate_sigmas) {
      const double cap = *options.truncate_sigmas * *options.truncate_sigmas * sigma2;
      rss = 0;
      for (double e : r.residuals) rss += std::min(e * e, cap);
    }
    sel.scores.push_back(rss / sigma2 + parameter_count(kind_of(r.surface)) * std::log(n));
  }
  // A kind whose surface departs from a simpler kind's by less than the noise anywhere over these
  // points is the simpler kind in disguise (a 1000-mm sphere over a 30-mm face that a few
  // neighbouring points bent): it may not win, however it scores. Simpler means fewer curvatures
  // that are not zero (plane, cylinder, cone, sphere, torus): curvature the data cannot resolve
  // is taken as none, so a 6-mm band of a cylinder wall that a sphere follows within the noise
  // stays a cylinder.
  const double sigma = std::sqrt(sigma2);
  auto disguise = [&](std::size_t i) -> std::string {
    for (std::size_t j = 0; j < sel.candidates.size(); ++j) {
      if (curvature_rank(kind_of(sel.candidates[j].surface)) >=
          curvature_rank(kind_of(sel.candidates[i].surface)))
        continue;
      double dev = 0;
      for (const Eigen::Vector3d& p : in.points)
        dev = std::max(dev, std::abs(signed_distance(sel.candidates[j].surface,
                                                     project(sel.candidates[i].surface, p))));
      if (dev < sigma)
        return std::string("within the noise of the ") +
               kind_name(kind_of(sel.candidates[j].surface));
    }
    return {};
  };
  const double extent = options.extent.value_or((hi - lo).norm());
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    std::optional<std::string> veto;
    if (options.reject_degenerate) veto = degenerate_for(sel.candidates[i].surface, extent);
    sel.vetoes.push_back(veto ? *veto : i > 0 ? disguise(i) : std::string());
  }
  // The first candidate allowed to win (the plane when it was fitted), then strictly lower
  // scores: ties keep the lower order. When every candidate is vetoed the first stands.
  for (std::size_t i = 0; i < sel.candidates.size(); ++i)
    if (sel.vetoes[i].empty()) {
      best = i;
      break;
    }
  for (std::size_t i = best + 1; i < sel.candidates.size(); ++i)
    if (sel.scores[i] < sel.scores[best] && sel.vetoes[i].empty()) best = i;
  sel.best = sel.candidates[best];
  if (in.points.size() != total)
    sel.best = on_every_point(sel.best, full.points, options,
                              options.reject_degenerate && sel.vetoes[best].empty(), extent);
  return sel;
}

}  // namespace c2c
