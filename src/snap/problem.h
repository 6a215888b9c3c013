// Internal to snap: the joint least-squares problem. Every face's surface is a block of one
// parameter vector (pack/unpack); relations are equality constraints on it; Problem::solve is
// Gauss-Newton on the points' orthogonal distances with the constraints, through the KKT system.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "c2c/fit/surface.h"
#include "c2c/snap/snap.h"

namespace c2c::snap_detail {

using Vec3 = Eigen::Vector3d;
using Eigen::VectorXd;

// A face's block: plane [n, d] (n.x = d); sphere [c, r]; cylinder [p, a, r]; cone [apex, a, half
// angle]; torus [c, a, R, r]. Directions are free 3-vectors held at unit length by a constraint;
// surfaces are made from normalised copies. The offsets of the scalars in the block:
constexpr int kPlaneOffsetAt = 3, kSphereRadiusAt = 3, kCylinderRadiusAt = 6, kConeAngleAt = 6,
              kTorusMajorAt = 6, kTorusMinorAt = 7;

struct FaceVars {
  SurfaceKind kind;
  int at = 0, n = 0;  // offset and size in the joint vector
  std::vector<Vec3> pts;
  double weight = 1;  // points represented per subsample point
  Vec3 centroid;
};

using ConstraintFn = std::function<VectorXd(const VectorXd&)>;

// One equality constraint block g(x) = 0 over the joint vector; faces it reads.
struct Constraint {
  ConstraintFn g;
  std::vector<int> faces;
  int relation = -1;  // index into the relation list; -1 for gauge and unit-length constraints
};

class Problem {
 public:
  // The faces' surfaces, each fitted to an even subsample of at most about max_points of its
  // points (weighted by the points each stands for).
  Problem(const std::vector<SnapFace>& faces, std::size_t max_points);

  int faces() const { return static_cast<int>(f_.size()); }
  SurfaceKind kind(int i) const { return f_[i].kind; }
  bool has_dir(int i) const { return kind(i) != SurfaceKind::kSphere; }
  bool is_axial(int i) const { return has_dir(i) && kind(i) != SurfaceKind::kPlane; }
  const VectorXd& start() const { return x0_; }

  // The parameters of face i in x, by name.
  Vec3 dir(const VectorXd& x, int i) const;       // unit normal or axis
  Vec3 pos(const VectorXd& x, int i) const;       // centre, axis point or apex
  double offset(const VectorXd& x, int i) const;  // a plane's, along its unit normal
  double radius(const VectorXd& x, int i) const;  // a cylinder's or a sphere's
  double half_angle(const VectorXd& x, int i) const { return x[f_[i].at + kConeAngleAt]; }
  double major_radius(const VectorXd& x, int i) const { return x[f_[i].at + kTorusMajorAt]; }
  double minor_radius(const VectorXd& x, int i) const { return x[f_[i].at + kTorusMinorAt]; }

  Surface surface(const VectorXd& x, int i) const;
  double rms(const VectorXd& x, int i) const;  // of face i's subsample

  // The gauge and unit-length constraints, always on.
  std::vector<Constraint> gauge() const;

  // Gauss-Newton with the constraints from `start`, moving only the faces `moving` says (the
  // others keep their values in `start`); `start` itself when the system cannot be solved.
  VectorXd solve(const std::vector<Constraint>& cons, const std::vector<bool>& moving,
                 const VectorXd& start, bool& converged) const;
  // The faces the relations among `cons` read.
  std::vector<bool> read_by(const std::vector<Constraint>& cons) const;

  const std::vector<Vec3>& points(int i) const { return f_[i].pts; }  // face i's subsample

 private:
  int dir_at(int i) const;
  void advance(VectorXd& x, const std::vector<int>& col, const VectorXd& dx, double& moved) const;
  std::vector<FaceVars> f_;
  VectorXd x0_;
};

}  // namespace c2c::snap_detail
