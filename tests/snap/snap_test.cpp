// Relation snapping on the library's exact surfaces, perturbed as a noisy fit would leave them.
#include "c2c/snap/snap.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <random>

#include "c2c/core/draws.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"

namespace c2c {
namespace {

using Vec3 = Eigen::Vector3d;

struct Case {
  std::vector<Surface> truth, perturbed;
  std::vector<std::vector<Vec3>> points;
  std::vector<std::pair<int, int>> adjacent;
  double noise = 0;
};

Vec3 tilt(const Vec3& d, std::mt19937& rng, double deg) {
  std::normal_distribution<double> n(0, 1);
  const Vec3 axis = draw_vector(n, rng).normalized();
  return Eigen::AngleAxisd(deg * 3.14159265358979 / 180, axis) * d;
}

// The model's surfaces (one per group) and noisy samples; every surface's direction tilted by
// `deg` and positions moved by `shift` noise sigmas.
Case make_case(const std::string& model, double noise_frac, double deg, double shift,
               unsigned seed) {
  const synth::ModelScan scan = synth::sample_model(
      synth::build_model(model), {.points = 30000, .noise = noise_frac, .seed = seed});
  Case c;
  c.noise = noise_frac * scan.truth.diagonal;
  std::map<int, int> of_group;
  for (const FaceInfo& f : scan.truth.faces)
    if (f.surface && !of_group.count(f.group)) {
      of_group[f.group] = static_cast<int>(c.truth.size());
      c.truth.push_back(*f.surface);
    }
  c.points.resize(c.truth.size());
  for (std::size_t i = 0; i < scan.cloud.size(); ++i)
    if (scan.truth.group[i] >= 0 && of_group.count(scan.truth.group[i]))
      c.points[of_group[scan.truth.group[i]]].push_back(scan.cloud.positions[i]);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);  // scaled where drawn: shift may be 0
  const double sd = shift * c.noise;
  for (const Surface& s : c.truth)
    c.perturbed.push_back(std::visit(
        [&](auto x) -> Surface {
          using T = std::decay_t<decltype(x)>;
          const Vec3 move = sd * draw_vector(n, rng);
          if constexpr (std::is_same_v<T, Plane>) {
            x.normal = tilt(x.normal, rng, deg);
            x.point += move;
          } else if constexpr (std::is_same_v<T, Sphere>) {
            x.center += move;
          } else if constexpr (std::is_same_v<T, Cone>) {
            x.axis_dir = tilt(x.axis_dir, rng, deg);
            x.apex += move;
          } else if constexpr (std::is_same_v<T, Cylinder>) {
            x.axis_dir = tilt(x.axis_dir, rng, deg);
            x.axis_point += move;
            x.radius += sd * n(rng);
          } else if constexpr (std::is_same_v<T, Torus>) {
            x.axis_dir = tilt(x.axis_dir, rng, deg);
            x.center += move;
          }  // (the library's truth has no B-spline faces to snap)
          return x;
        },
        s));
  // Touching faces: all pairs whose samples come within 3% of the diagonal of each other.
  for (std::size_t a = 0; a < c.points.size(); ++a)
    for (std::size_t b = a + 1; b < c.points.size(); ++b) {
      bool near = false;
      for (std::size_t i = 0; i < c.points[a].size() && !near; i += 7)
        for (std::size_t j = 0; j < c.points[b].size() && !near; j += 7)
          near = (c.points[a][i] - c.points[b][j]).norm() < 0.03 * scan.truth.diagonal;
      if (near) c.adjacent.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  return c;
}

SnapResult run(const Case& c) {
  std::vector<SnapFace> in;
  for (std::size_t i = 0; i < c.truth.size(); ++i) in.push_back({c.perturbed[i], c.points[i]});
  SnapOptions opt;
  opt.noise = c.noise;
  opt.adjacent = c.adjacent;
  return snap_relations(in, opt);
}

Vec3 direction(const Surface& s) {
  if (auto* p = std::get_if<Plane>(&s)) return p->normal;
  if (auto* p = std::get_if<Cylinder>(&s)) return p->axis_dir;
  if (auto* p = std::get_if<Cone>(&s)) return p->axis_dir;
  if (auto* p = std::get_if<Torus>(&s)) return p->axis_dir;
  return Vec3::Zero();
}

int count(const SnapResult& r, RelationKind k) {
  return static_cast<int>(std::count_if(r.relations.begin(), r.relations.end(),
                                        [k](const Relation& x) { return x.kind == k; }));
}

TEST(Snap, BlockBecomesExactlyRectangular) {
  const Case c = make_case("block", 0.002, 1.0, 0.5, 3);
  const SnapResult r = run(c);
  EXPECT_EQ(count(r, RelationKind::kParallel), 3);       // three pairs of opposite faces
  EXPECT_EQ(count(r, RelationKind::kPerpendicular), 3);  // between the three directions
  EXPECT_TRUE(r.dropped.empty());
  for (std::size_t a = 0; a < r.surfaces.size(); ++a)
    for (std::size_t b = a + 1; b < r.surfaces.size(); ++b) {
      const double dot = std::abs(direction(r.surfaces[a]).dot(direction(r.surfaces[b])));
      // Imposed exactly: perpendicular dots are rounding; near 1 a cosine hides angles under ~1e-8
      // rad, and 1 - 1e-12 allows 1.4e-6 rad.
      EXPECT_TRUE(dot < 1e-9 || dot > 1 - 1e-12) << a << " " << b << " " << dot;
    }
  for (std::size_t i = 0; i < r.surfaces.size(); ++i) {
    // The input was moved by a normal of half the noise's sigma: snapping back costs no more in
    // rms.
    EXPECT_LT(r.rms_after[i], std::sqrt(std::pow(r.rms_before[i], 2) + std::pow(0.5 * c.noise, 2)));
    // Closer to the truth than the perturbed input: the directions are the true ones.
    // The input is 1 degree off (1 - cos = 1.5e-4); a frame refit on 30,000 points at sigma
    // 0.15 mm is off by ~1e-4 rad (1 - cos ~ 5e-9): 1e-5 tells the two apart.
    EXPECT_GT(std::abs(direction(r.surfaces[i]).dot(direction(c.truth[i]))), 1 - 1e-5);
  }
}

TEST(Snap, FilletsBecomeTangentToTheirPlanes) {
  const Case c = make_case("filleted_block", 0.002, 0.5, 0.5, 4);
  const SnapResult r = run(c);
  EXPECT_GE(count(r, RelationKind::kTangent), 8);  // four fillets, two planes each
  for (const Relation& rel : r.relations) {
    if (rel.kind != RelationKind::kTangent) continue;
    const auto& pl = std::get<Plane>(r.surfaces[rel.a]);
    const auto& cy = std::get<Cylinder>(r.surfaces[rel.b]);
    // Tangency imposed exactly: rounding at coordinates of ~60 mm.
    EXPECT_NEAR(std::abs(pl.normal.dot(cy.axis_point - pl.point)), cy.radius, 1e-9);
    EXPECT_NEAR(pl.normal.dot(cy.axis_dir), 0, 1e-9);
  }
}

TEST(Snap, CounterboreIsCoaxial) {
  const Case c = make_case("counterbore", 0.002, 0.5, 0.5, 5);
  const SnapResult r = run(c);
  EXPECT_GE(count(r, RelationKind::kCoaxial), 1);
}

// The tee's two equal cylinders: axes that miss each other by a fraction of the noise are made
// to cross exactly (the nearly singular curve otherwise defeats the arrangement of the solid).
TEST(Snap, TeeAxesCrossExactly) {
  const Case c = make_case("tee", 0.002, 0.3, 0.5, 6);
  const SnapResult r = run(c);
  ASSERT_EQ(count(r, RelationKind::kIntersectingAxes), 1);
  std::vector<Cylinder> cyl;
  for (const Surface& s : r.surfaces)
    if (auto* p = std::get_if<Cylinder>(&s)) cyl.push_back(*p);
  ASSERT_EQ(cyl.size(), 2u);
  const Vec3 n = cyl[0].axis_dir.cross(cyl[1].axis_dir).normalized();
  // Imposed exactly: 1e-9 here and in the next two is rounding.
  EXPECT_LT(std::abs((cyl[1].axis_point - cyl[0].axis_point).dot(n)), 1e-9);
  EXPECT_NEAR(cyl[0].radius, cyl[1].radius, 1e-9);             // equal radius kept as well
  EXPECT_NEAR(cyl[0].axis_dir.dot(cyl[1].axis_dir), 0, 1e-9);  // and perpendicular
  // Refit on thousands of points at sigma 0.19 mm: a radius SE of ~0.003 mm, well under 0.05.
  EXPECT_NEAR(cyl[0].radius, 10, 0.05);
}

// A relation the points contradict is dropped: two planes 2.5 degrees apart over a long
// extent cannot be made parallel without leaving their points.
TEST(Snap, ContradictedRelationIsDropped) {
  std::vector<Vec3> a, b;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 0.01);
  const double t = std::tan(2.5 * 3.14159265358979 / 180);
  for (int i = 0; i < 2000; ++i) {
    const double x = (i % 50) * 2.0, y = (i / 50) * 2.0;
    a.emplace_back(x, y, n(rng));
    b.emplace_back(x, y, 10 + t * x + n(rng));
  }
  const Plane pa{{50, 40, 0}, {0, 0, 1}};
  const Plane pb{{50, 40, 10 + 50 * t}, Vec3(-t, 0, 1).normalized()};
  SnapOptions opt;
  opt.noise = 0.01;
  const SnapResult r = snap_relations({{pa, a}, {pb, b}}, opt);
  EXPECT_TRUE(r.relations.empty());
  ASSERT_EQ(r.dropped.size(), 1u);
  EXPECT_EQ(r.dropped[0].kind, RelationKind::kParallel);
  EXPECT_LE(r.rms_after[1], r.rms_before[1] + 1e-9);  // refitted, unconstrained
}

// Points on a cylinder of the given axis through (x, 0, 0): heights 0 to `height` along it,
// radial noise sigma 0.01.
std::vector<Vec3> cylinder_points(double x, double radius, double height, const Vec3& axis,
                                  int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 0.01);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 a = axis.normalized(), e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i) {
    const double t = 2 * 3.14159265358979 * u(rng), h = height * u(rng), r = radius + n(rng);
    out.push_back(Vec3(x, 0, 0) + h * a + r * (std::cos(t) * e1 + std::sin(t) * e2));
  }
  return out;
}

bool related(const SnapResult& r, RelationKind k, int a, int b) {
  for (const std::vector<Relation>* list : {&r.relations, &r.dropped})
    for (const Relation& q : *list)
      if (q.kind == k && ((q.a == a && q.b == b) || (q.a == b && q.b == a))) return true;
  return false;
}

// Radii 0.7 and 1.4 tolerances above the largest face's: the middle one is near both, the last
// near only the middle one. Grouped around the largest face, the last is not related to it,
// as a union of near pairs would relate it.
TEST(Snap, RadiiThatOnlyChainAreNotRelated) {
  SnapOptions opt;
  opt.noise = 0.01;
  const double tol = opt.distance_sigmas * opt.noise;
  std::vector<std::vector<Vec3>> points;
  std::vector<SnapFace> in;
  for (int i = 0; i < 3; ++i) {
    const double r = 5 + 0.7 * tol * i;
    points.push_back(cylinder_points(40.0 * i, r, 20, Vec3::UnitZ(), 3000 - 1000 * i, 11 + i));
    in.push_back({Cylinder{Vec3(40.0 * i, 0, 0), Vec3::UnitZ(), r}, {}});
  }
  for (int i = 0; i < 3; ++i) in[i].points = points[i];  // SnapFace views its points
  const SnapResult r = snap_relations(in, opt);
  EXPECT_TRUE(related(r, RelationKind::kEqualRadius, 0, 1));
  EXPECT_FALSE(related(r, RelationKind::kEqualRadius, 0, 2));
  EXPECT_FALSE(related(r, RelationKind::kEqualRadius, 1, 2));
  EXPECT_EQ(count(r, RelationKind::kParallel), 2);  // the axes are exactly parallel
}

// Two bores 16 mm apart whose axes lean 13 degrees apart in one plane cross 69 mm past their
// 12 mm of points: no relation (a tee's axes cross where its faces are, see above).
TEST(Snap, AxesCrossingFarFromTheFacesAreNoRelation) {
  const double lean = 13 * 3.14159265358979 / 180;
  const Vec3 b_axis(-std::sin(lean), 0, std::cos(lean));
  SnapOptions opt;
  opt.noise = 0.01;
  const SnapResult r = snap_relations(
      {{Cylinder{Vec3::Zero(), Vec3::UnitZ(), 4},
        cylinder_points(0, 4, 12, Vec3::UnitZ(), 2000, 3)},
       {Cylinder{Vec3(16, 0, 0), b_axis, 4}, cylinder_points(16, 4, 12, b_axis, 2000, 4)}},
      opt);
  EXPECT_FALSE(related(r, RelationKind::kIntersectingAxes, 0, 1));
  EXPECT_TRUE(related(r, RelationKind::kEqualRadius, 0, 1));  // the pair is otherwise related
}

// A plate with 94 bores on a grid, 100 faces: every bore's radius is made equal to the others'
// and its axis parallel to the plate's normal, at 300 points a face.
TEST(Snap, HundredFacesKeepTheirRelations) {
  const Case c = make_case("hole_plate_100", 0.002, 0.3, 0.5, 8);
  const SnapResult r = run(c);
  int bores = 0;
  for (const Surface& s : c.truth) bores += std::holds_alternative<Cylinder>(s);
  ASSERT_EQ(bores, 94);
  EXPECT_EQ(count(r, RelationKind::kEqualRadius), bores - 1);
  // The bores and the bottom on the top's normal, each side on its opposite side's.
  EXPECT_EQ(count(r, RelationKind::kParallel), bores + 3);
  std::vector<double> radii;
  for (const Surface& s : r.surfaces)
    if (const auto* cyl = std::get_if<Cylinder>(&s)) radii.push_back(cyl->radius);
  for (double radius : radii) EXPECT_NEAR(radius, radii.front(), 1e-9);  // made equal exactly
  // One radius fitted on 94 x 300 points at sigma 0.5 mm: an SE of ~0.003 mm, and the distance
  // fit's bias of about sigma^2 / 2r = 0.03 mm outward.
  EXPECT_NEAR(radii.front(), 4, 0.06);
}

}  // namespace
}  // namespace c2c
