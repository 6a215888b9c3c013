#include "c2c/snap/snap.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "c2c/core/deadline.h"
#include "c2c/core/error.h"
#include "problem.h"
#include "relations.h"

namespace c2c {

std::string relation_name(RelationKind k) {
  switch (k) {
    case RelationKind::kParallel:
      return "parallel";
    case RelationKind::kPerpendicular:
      return "perpendicular";
    case RelationKind::kCoplanar:
      return "coplanar";
    case RelationKind::kCoaxial:
      return "coaxial";
    case RelationKind::kConcentric:
      return "concentric";
    case RelationKind::kEqualRadius:
      return "equal_radius";
    case RelationKind::kTangent:
      return "tangent";
    case RelationKind::kIntersectingAxes:
      return "intersecting_axes";
  }
  return "parallel";
}

namespace {

using snap_detail::Constraint;
using snap_detail::Problem;
using snap_detail::VectorXd;

// Whether a relation holds on its own: the face of its pair with fewer points, brought with the
// relation's constraint alone to the other's own refit (a class's leader: the face that moves
// least in the joint fit), stays within its bound. One-face solves, whatever the part's size.
class AloneCheck {
 public:
  AloneCheck(const Problem& pb, const snap_detail::Detected& found,
             const std::vector<std::size_t>& points, const std::vector<Constraint>& gauge,
             const std::vector<double>& bounds)
      : pb_(pb),
        found_(found),
        points_(points),
        gauge_(gauge),
        bounds_(bounds),
        fitted_(pb.start()),
        refit_(pb.faces(), false) {}

  bool holds(std::size_t k) {
    const Relation& r = found_.relations[k];
    const auto [held, moved] =
        points_[r.a] >= points_[r.b] ? std::pair(r.a, r.b) : std::pair(r.b, r.a);
    std::vector<bool> moving(pb_.faces(), false);
    bool converged = false;
    if (!refit_[held]) {
      moving[held] = refit_[held] = true;
      fitted_ = pb_.solve(gauge_, moving, fitted_, converged);
      moving[held] = false;
    }
    moving[moved] = true;
    std::vector<Constraint> alone = gauge_;
    alone.push_back(found_.constraints[k]);
    const VectorXd x = pb_.solve(alone, moving, fitted_, converged);
    return converged && pb_.rms(x, moved) <= bounds_[moved];
  }

 private:
  const Problem& pb_;
  const snap_detail::Detected& found_;
  const std::vector<std::size_t>& points_;
  const std::vector<Constraint>& gauge_;
  const std::vector<double>& bounds_;
  VectorXd fitted_;          // the start, with the held faces refitted on their own
  std::vector<bool> refit_;  // which faces fitted_ holds refitted
};

// The joint fit honouring as many of the relations as the residual bounds allow. A face's
// residual may grow to sqrt(rms_before^2 + (growth_sigmas noise)^2). First every relation that
// fails alone goes; then the conflicts are among several relations: while the joint fit cannot
// make them all exact, the one it leaves furthest from exact goes; while a face outgrows its
// bound, the last-detected active relation on the worst face goes; and the fit is solved again.
// `active` says which relations stand.
VectorXd honour(const Problem& pb, const snap_detail::Detected& found,
                const std::vector<std::size_t>& points, const std::vector<double>& rms_before,
                const SnapOptions& opt, std::vector<bool>& active) {
  const std::vector<Relation>& rel = found.relations;
  const int nf = pb.faces();
  const VectorXd& x0 = pb.start();
  const std::vector<Constraint> base = pb.gauge();
  std::vector<double> bounds;
  for (double r : rms_before)
    bounds.push_back(std::sqrt(r * r + std::pow(opt.growth_sigmas * opt.noise, 2)));
  const Deadline deadline = Deadline::limit(opt.time_limit_s);
  active.assign(rel.size(), true);
  AloneCheck alone(pb, found, points, base, bounds);
  for (std::size_t k = 0; k < rel.size() && !deadline.passed(); ++k) active[k] = alone.holds(k);
  VectorXd x = x0;
  for (;;) {
    if (deadline.passed()) {
      std::fill(active.begin(), active.end(), false);
      return x0;  // out of time: the fits stay as they were, no relation is claimed
    }
    std::vector<Constraint> now = base;
    for (const Constraint& c : found.constraints)
      if (active[c.relation]) now.push_back(c);
    bool converged = false;
    x = pb.solve(now, pb.read_by(now), x0, converged);
    int worst = -1;
    double excess = 0;
    for (int i = 0; i < nf; ++i) {
      const double r = pb.rms(x, i);
      if (r > bounds[i] && r / bounds[i] > excess) {
        excess = r / bounds[i];
        worst = i;
      }
    }
    if (converged && worst < 0) return x;
    int drop = -1;
    if (!converged) {  // the relations cannot all hold: the one left furthest from exact goes
      double most = -1;
      for (std::size_t k = 0; k < rel.size(); ++k)
        if (active[k])
          if (const double v = found.constraints[k].g(x).cwiseAbs().maxCoeff(); !(v <= most)) {
            most = v;
            drop = static_cast<int>(k);
          }
    } else {  // the last-detected active relation on the worst face
      for (int k = static_cast<int>(rel.size()) - 1; k >= 0 && drop < 0; --k)
        if (active[k] && (rel[k].a == worst || rel[k].b == worst)) drop = k;
    }
    if (drop < 0) return x0;  // nothing left to drop: keep the unsnapped fits
    active[drop] = false;
  }
}

}  // namespace

SnapResult snap_relations(const std::vector<SnapFace>& faces, const SnapOptions& opt) {
  if (!(opt.noise > 0)) throw Error(ErrorCode::kInternal, "snap_relations: noise must be positive");
  if (faces.empty()) return {};
  const Problem pb(faces, opt.max_points_per_face);
  SnapResult out;
  for (int i = 0; i < pb.faces(); ++i) out.rms_before.push_back(pb.rms(pb.start(), i));
  std::vector<std::size_t> points;
  for (const SnapFace& f : faces) points.push_back(f.points.size());
  const snap_detail::Tolerances tol{std::sin(opt.angle_deg * std::numbers::pi / 180),
                                    opt.distance_sigmas * opt.noise};
  const snap_detail::Detected found = snap_detail::detect_relations(pb, points, opt.adjacent, tol);
  std::vector<bool> active;
  const VectorXd x = honour(pb, found, points, out.rms_before, opt, active);
  for (std::size_t k = 0; k < found.relations.size(); ++k)
    (active[k] ? out.relations : out.dropped).push_back(found.relations[k]);
  for (int i = 0; i < pb.faces(); ++i) {
    out.surfaces.push_back(pb.surface(x, i));
    out.rms_after.push_back(pb.rms(x, i));
  }
  return out;
}

}  // namespace c2c
