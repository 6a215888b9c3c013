#include "c2c/brep/closure.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

#include "c2c/core/deadline.h"
#include "c2c/core/point_cloud.h"

namespace c2c {

namespace {

bool usable(const SolidResult& s) { return !s.shape.is_null() && s.closed && s.valid; }

std::string too_partial(double inferred, double allowed) {
  return "the scan covers too little of the part: " + std::to_string(std::lround(100 * inferred)) +
         "% of a closed solid's area would be inferred (at most " +
         std::to_string(std::lround(100 * allowed)) + "% allowed)";
}

// Where a face's points end along `n`: not at the outermost point, which the noise carries past
// the edge (about 3 sigma out: 0.27 mm under a 3-view panel's bottom, 1.1% of its volume), but
// at the edge of the points' blurred density. Points spread evenly up to an edge t0 and scattered
// by Gaussian noise sigma along n leave rho sigma / sqrt(2 pi) of them beyond it, with rho their
// count per unit of t, measured between 9 and 6 sigma inside the outermost point (where the edge
// no longer thins them); the edge is where that many lie beyond. The scan's sigma stands for the
// noise along n, which a scanner's noise along its rays makes smaller on a side face: then the
// edge reads up to 0.4 sigma too far in. One face at a time: a face's points spread evenly up to
// where it meets the plane (a side ending at an unseen bottom), while a face parallel to it
// nearby would read as a density the edge does not have. Where few points reach the extreme (a
// cylinder's tangent line), the outermost point stays.
double edge_along(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& n, double noise) {
  double far = -1e300;
  for (const auto& p : points) far = std::max(far, n.dot(p));
  if (!(noise > 0)) return far;
  std::vector<double> top;  // the projections within 9 sigma of the outermost
  std::size_t inside = 0;   // of them, those over 6 sigma in
  for (const auto& p : points)
    if (const double t = n.dot(p); t >= far - 9 * noise) {
      top.push_back(t);
      inside += t < far - 6 * noise;
    }
  const double beyond = static_cast<double>(inside) / (3 * std::sqrt(2 * std::numbers::pi));
  const auto k = static_cast<std::size_t>(std::lround(beyond));
  if (k >= top.size()) return far;
  std::nth_element(top.begin(), top.begin() + std::ptrdiff_t(k), top.end(), std::greater<>());
  return top[k];
}

// Where the scan ends along `n`: the farthest of the seen faces' edges, moved in from the
// outermost point of the scan by no more than the 3 sigma the noise carries that point out (the
// faces' edges may lie further in where other points reach beyond them: a region no surface
// explains, which the closing planes still enclose; and a face seen densely in its middle and
// sparsely near its end would read an edge too far in).
double extent_along(const std::vector<SolidFace>& faces, std::span<const Eigen::Vector3d> points,
                    const Eigen::Vector3d& n, double noise) {
  const double far = edge_along(points, n, 0);
  if (!(noise > 0)) return far;
  std::optional<double> edge;
  for (const SolidFace& f : faces)
    if (!f.points.empty()) edge = std::max(edge.value_or(-1e300), edge_along(f.points, n, noise));
  return edge ? std::clamp(*edge, far - 3 * noise, far) : far;
}

// Candidate faces for what the scan did not see: the six planes that bound the scan in the part's
// own frame where its faces end (extent_along), where no plane of `faces` already bounds. The
// frame: the support's normal, else its largest plane's; the direction most perpendicular to it
// among the other planes and axes; and their cross product.
std::vector<Plane> closing_planes(const std::vector<SolidFace>& faces,
                                  std::span<const Eigen::Vector3d> points,
                                  const std::optional<Plane>& support, double noise) {
  constexpr double kNearDeg = 5;         // a direction within it is the same direction
  constexpr double kBoundedFrac = 0.02;  // of the diagonal: a fitted plane that near bounds
  const double near = kNearDeg * std::numbers::pi / 180;
  const double diagonal = bounding_box(points).diagonal();
  // Plane normals and cylinder axes; the first direction is the largest plane's normal (the
  // largest cylinder's axis when there is no plane).
  std::vector<Eigen::Vector3d> dirs;
  std::size_t most_plane = 0, most_cylinder = 0;
  Eigen::Vector3d plane_dir = Eigen::Vector3d::Zero(), cylinder_dir = Eigen::Vector3d::Zero();
  for (const SolidFace& f : faces)
    if (const auto* p = std::get_if<Plane>(&f.surface)) {
      dirs.push_back(p->normal);
      if (f.points.size() > most_plane) most_plane = f.points.size(), plane_dir = p->normal;
    } else if (const auto* c = std::get_if<Cylinder>(&f.surface)) {
      dirs.push_back(c->axis_dir);
      if (f.points.size() > most_cylinder)
        most_cylinder = f.points.size(), cylinder_dir = c->axis_dir;
    }
  const Eigen::Vector3d d1 = support              ? support->normal
                             : plane_dir.isZero() ? cylinder_dir
                                                  : plane_dir;
  if (d1.isZero()) return {};
  Eigen::Vector3d d2, d3;
  orthonormal_frame(d1, d2, d3);
  double best = std::sin(near);
  for (const Eigen::Vector3d& d : dirs)
    if (std::abs(d.dot(d1)) < best) {
      best = std::abs(d.dot(d1));
      d2 = (d - d.dot(d1) * d1).normalized();
    }
  d3 = d1.cross(d2);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  std::vector<Plane> out;
  for (const Eigen::Vector3d& axis : {d1, d2, d3})
    for (double sense : {1.0, -1.0}) {
      const Eigen::Vector3d n = sense * axis;
      const double extent = extent_along(faces, points, n, noise);
      bool bounded = false;
      for (const SolidFace& f : faces)
        if (const auto* p = std::get_if<Plane>(&f.surface))
          bounded = bounded || (std::abs(p->normal.dot(n)) > std::cos(near) &&
                                std::abs(n.dot(p->point) - extent) < kBoundedFrac * diagonal);
      if (!bounded) out.push_back({c + (extent - n.dot(c)) * n, n});
    }
  return out;
}

}  // namespace

double inferred_area_fraction(const SolidResult& s, int seen_source) {
  double all = 0, inferred = 0;
  for (const SolidResultFace& f : s.faces) {
    all += f.area;
    if (f.inferred && f.source != seen_source) inferred += f.area;
  }
  return all > 0 ? inferred / all : 1;
}

Closure close_solid(std::vector<SolidFace> faces, std::span<const Eigen::Vector3d> scan,
                    const ClosureOptions& opt) {
  const Deadline deadline = Deadline::limit(opt.solid.time_limit_s);  // for every attempt
  Closure c;
  const int support = opt.support ? static_cast<int>(faces.size()) : -1;  // its source
  if (opt.support) {
    faces.push_back({*opt.support, {}, {}, true});
    c.closing.push_back(*opt.support);
  }
  auto inferred = [support](const SolidResult& s) { return inferred_area_fraction(s, support); };
  c.solid = build_solid(faces, opt.solid);
  if (usable(c.solid) && inferred(c.solid) > opt.max_inferred_area) {
    c.solid.note = too_partial(inferred(c.solid), opt.max_inferred_area);
    c.solid.shape = Shape();
    c.outcome = ClosureOutcome::kTooPartial;
  }
  const bool one_side = opt.one_view && !opt.support;  // nothing may be inferred
  if (one_side && !usable(c.solid) && c.solid.note.empty())
    c.solid.note = "a single range image shows one side of the part: no closed solid is supported";
  if (!one_side && (!usable(c.solid) || c.solid.explained < opt.well_explained)) {
    const std::vector<Plane> closing = closing_planes(faces, scan, opt.support, opt.noise);
    for (const Plane& p : closing) faces.push_back({p, {}, {}});
    SolidOptions again = opt.solid;
    again.span_box = faces.size() <= opt.max_faces_spanning_box;
    again.time_limit_s = deadline.option_left(0.1);
    // On a support that leaves no side to close, spanning the box alone may close what the
    // margins left open (a side seen only in part, behind the next object).
    const bool differs = !closing.empty() || (opt.support && again.span_box && !opt.solid.span_box);
    SolidResult retry = differs ? build_solid(faces, again) : SolidResult{};
    const double retry_inferred = inferred(retry);
    const bool better =
        usable(retry) && (!usable(c.solid) || retry.explained > c.solid.explained + opt.min_gain);
    if (better && retry_inferred <= opt.max_inferred_area) {
      c.solid = std::move(retry);
      c.closing.insert(c.closing.end(), closing.begin(), closing.end());
    } else if (better && !usable(c.solid)) {  // else the first solid stands
      c.solid.note = too_partial(retry_inferred, opt.max_inferred_area);
      c.outcome = ClosureOutcome::kTooPartial;
    }
  }
  const double min_explained = one_side ? opt.min_explained_one_view : opt.min_explained;
  if (usable(c.solid) && c.solid.explained < min_explained) {
    c.solid.note = "no closed solid explains the scan: the best one has only " +
                   std::to_string(std::lround(100 * c.solid.explained)) +
                   "% of the points on its faces";
    c.solid.shape = Shape();
    c.outcome = ClosureOutcome::kUnexplained;
  }
  if (usable(c.solid)) {
    c.outcome = ClosureOutcome::kClosed;
  } else {  // no solid: none is closed or valid or has mass (its note and evidence stay)
    c.solid.shape = Shape();
    c.solid.closed = c.solid.valid = false;
    c.solid.mass = {};
    c.closing.clear();
  }
  return c;
}

}  // namespace c2c
