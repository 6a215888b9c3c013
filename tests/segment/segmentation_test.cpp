// Segmentation of synthetic scans against their ground truth. The IoU, coverage and type-accuracy
// thresholds are regression floors a little under what the segmentation reaches on these inputs
// (BENCHMARKS.md has the measured figures); the tolerances on points and parameters come from the
// scan's noise, as each test says.
#include "c2c/segment/segmentation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iomanip>
#include <map>
#include <random>
#include <sstream>

#include "c2c/core/draws.h"
#include "c2c/eval/segmentation_metrics.h"
#include "c2c/neigh/knn_index.h"
#include "c2c/neigh/normals.h"
#include "c2c/synth/model_library.h"
#include "c2c/synth/sample_model.h"
#include "c2c/synth/virtual_scanner.h"

namespace c2c {
namespace {

struct SegRun {
  synth::ModelScan scan;
  Segmentation seg;
  eval::SegmentationMetrics metrics;
};

// Positions only, as a scan would come: normals estimated here, over as many neighbours as
// `convert` takes at this noise.
SegRun segment_scan(synth::ModelScan scan, SegmentOptions opt = {}, ScanStats* local = nullptr) {
  SegRun r{std::move(scan), {}, {}};
  PointCloud cloud;
  cloud.positions = r.scan.cloud.positions;
  const KnnIndex index(cloud.positions);
  const ScanStats stats = compute_scan_stats(cloud.positions, index);
  if (local) *local = stats;
  const Neighborhoods graph = knn_graph(cloud.positions, index, {.k = 12, .symmetric = true});
  const int kn = normal_neighbours(stats);
  const auto normals = kn <= 12 ? estimate_normals(cloud.positions, graph)
                                : estimate_normals(cloud.positions, index, kn);
  if (kn > 12) opt.normal_neighbours = kn;  // as convert_scan does
  r.seg = segment_by_fitting(cloud, graph, normals, stats, opt);
  eval::Labelled truth, pred;
  truth.labels = r.scan.truth.group;
  for (const auto& f : r.scan.truth.faces) {
    truth.surfaces[f.group] = f.surface;
    if (!f.surface) truth.free_form.insert(f.group);
  }
  pred.labels = r.seg.labels;
  for (std::size_t f = 0; f < r.seg.faces.size(); ++f)
    pred.surfaces[int(f)] = r.seg.faces[f].surface;
  r.metrics = eval::evaluate_segmentation(truth, pred, r.scan.truth.diagonal);
  return r;
}

SegRun segment_model(const std::string& model, std::size_t points, double noise,
                     SegmentOptions opt = {}) {
  return segment_scan(
      synth::sample_model(synth::build_model(model), {.points = points, .noise = noise, .seed = 5}),
      opt);
}

TEST(Segmentation, CounterboreFacesKindsAndParameters) {
  const SegRun r = segment_model("counterbore", 30000, 0.001);
  EXPECT_GE(r.metrics.mean_iou, 0.9);
  EXPECT_EQ(r.metrics.type_accuracy, 1.0);
  EXPECT_GE(r.metrics.coverage, 0.97);
  // 9 groups, one per face: 0.15 allows one segment more or fewer (1/9 = 0.11), not two.
  EXPECT_NEAR(r.metrics.segments_per_group, 1.0, 0.15);
  // Noise 0.075 mm over the bores' ~1,700 and ~1,300 points: a radius SE of ~2e-3 mm, 3e-4 of
  // r = 6; 0.01 leaves room for points the segmentation gives the wrong face.
  EXPECT_LT(r.metrics.radius_error, 0.01);
  std::map<SurfaceKind, int> kinds;
  for (const auto& f : r.seg.faces)
    // The smallest true face, the counterbore's floor (267 of 9,516 mm^2), gets ~840 points: 300
    // keeps every true face and drops slivers. 7 planes: the block's 6 and that floor.
    if (f.surface && f.points.size() > 300) ++kinds[kind_of(*f.surface)];
  EXPECT_EQ(kinds[SurfaceKind::kPlane], 7);
  EXPECT_EQ(kinds[SurfaceKind::kCylinder], 2);
  // Every face with a surface says which rule gave it its kind. On an ideal scan the planes score
  // lowest; a bore may be a cylinder because the cone that scored lower is degenerate.
  for (const auto& f : r.seg.faces) {
    if (!f.surface) continue;
    EXPECT_FALSE(f.kind_rule.empty()) << kind_name(kind_of(*f.surface));
    if (f.points.size() <= 300) continue;
    if (kind_of(*f.surface) == SurfaceKind::kPlane) {
      EXPECT_EQ(f.kind_rule, "the lowest score against the noise (BIC)");
    } else if (f.kind_rule != "the lowest score against the noise (BIC)") {
      EXPECT_EQ(f.kind_rule,
                "a cone scored lower but was vetoed: cone half-angle under 1 degree (a cylinder)");
    }
  }
}

// A scan of more than twice `coarse_points` is segmented on a subsample of about that many and
// its labels carried to every point: the same faces, kinds and parameters as the whole scan's.
TEST(Segmentation, LargeScansSegmentOnASubsampleWithTheWholeScansQuality) {
  SegmentOptions coarse;
  coarse.coarse_points = 8000;  // a subsample of every 8th point
  const SegRun r = segment_model("counterbore", 60000, 0.001, coarse);
  SegmentOptions whole;
  whole.coarse_points = 0;
  const SegRun w = segment_model("counterbore", 60000, 0.001, whole);
  // The subsample's route ran: labels carried from an eighth of the points and settled at the
  // boundaries are not the whole scan's.
  EXPECT_NE(r.seg.labels, w.seg.labels);
  EXPECT_GE(r.metrics.mean_iou, 0.9);
  EXPECT_GE(r.metrics.mean_iou, w.metrics.mean_iou - 0.02);
  EXPECT_EQ(r.metrics.type_accuracy, 1.0);
  EXPECT_GE(r.metrics.coverage, 0.97);
  // The same bounds as in CounterboreFacesKindsAndParameters.
  EXPECT_NEAR(r.metrics.segments_per_group, 1.0, 0.15);
  EXPECT_LT(r.metrics.radius_error, 0.01);
  // Every labelled point lies within the tolerance of its face (3.5 sigma, about 1 point in 2000
  // beyond it: the noise is 0.1% of the diagonal), and its residual is its distance.
  const double tolerance = 3.5 * 0.001 * r.scan.truth.diagonal;
  for (std::size_t i = 0; i < r.seg.labels.size(); ++i) {
    const int l = r.seg.labels[i];
    if (l < 0 || !r.seg.faces[l].surface) continue;
    ASSERT_LE(std::abs(r.seg.residuals[i]), tolerance) << "point " << i;
    // The same distance computed again: 1e-9 is rounding at coordinates of ~60 mm.
    ASSERT_NEAR(r.seg.residuals[i],
                signed_distance(*r.seg.faces[l].surface, r.scan.cloud.positions[i]), 1e-9);
  }
}

// An elbow's 3-mm wall under 1% noise (0.73 mm), which the scan's local fits read as about twice
// that: the walls grow into one face, which the valley between its residuals' two clusters
// splits into the inner and the outer torus (without the split, one torus takes both).
TEST(Segmentation, ThinWallsUnderHeavyNoiseComeApart) {
  const SegRun r = segment_model("elbow", 60000, 0.01);
  std::vector<double> tubes;
  for (const auto& f : r.seg.faces)
    if (f.surface && kind_of(*f.surface) == SurfaceKind::kTorus && f.points.size() > 10000)
      tubes.push_back(std::get<Torus>(*f.surface).minor_radius);
  std::sort(tubes.begin(), tubes.end());
  ASSERT_EQ(tubes.size(), 2u);
  // SE ~0.01 mm over 10,000+ points; the split at the valley between the walls cuts each wall's
  // noise ~2 sigma out, biasing each radius by up to ~0.1 mm. 0.4 mm leaves room over that.
  EXPECT_NEAR(tubes[0], 7.0, 0.4);
  EXPECT_NEAR(tubes[1], 10.0, 0.4);
  EXPECT_GE(r.metrics.mean_iou, 0.3);  // now 0.34; the end rings (3 mm wide) are not found
}

// A flat plate scanned whole has walls as tall as a few noise sigmas: its hole walls must stay
// cylinders and the 6 x 12 mm end of its jaw a plane, whatever the region saw while it grew.
TEST(Segmentation, NarrowFacesOfAPlateKeepTheirKinds) {
  const SegRun r = segment_model("wrench", 100000, 0.002);
  EXPECT_EQ(r.metrics.type_accuracy, 1.0);
  // 11 groups (7 planes, 4 cylinder surfaces), each over 500 points: 0.1 allows one extra segment.
  EXPECT_NEAR(r.metrics.segments_per_group, 1.0, 0.1);
  std::map<SurfaceKind, int> kinds;
  for (const auto& f : r.seg.faces)
    if (f.surface && f.points.size() > 500) ++kinds[kind_of(*f.surface)];
  EXPECT_EQ(kinds[SurfaceKind::kPlane], 7);
  // The 15-, 18- and 8-mm rounds. The 15-mm end's two CAD faces lie on one surface and are one
  // face. The 4-mm hole (about 1,900 points) is lost at this seed: the faces show 1.19 times the
  // local noise estimate, which reads 17% under the true sigma, and segmented at the true sigma
  // its points go to a cone and small planes (NOTES.md, segment).
  EXPECT_GE(kinds[SurfaceKind::kCylinder], 3);
  EXPECT_EQ(kinds[SurfaceKind::kSphere] + kinds[SurfaceKind::kTorus], 0);
}

// The factor over the local estimate as noise_rule writes it (three significant digits).
std::string noise_factor(const Segmentation& s, const ScanStats& local) {
  std::ostringstream o;
  o << std::setprecision(3) << s.noise / local.noise;
  return o.str();
}

// A depth camera's noise is mostly shared by neighbouring pixels, so the local estimate reads it
// at about half (BENCHMARKS.md, "The depth-camera sensor model"); segmented with that, the table
// splits along its warp. The faces show more noise, and the scan segmented again with it splits
// less (measured over seeds 1-4: mean IoU 0.919 against 0.878, segments per group 1.31 against
// 1.81). Not on every seed by IoU: at seed 2 the table still splits in two planes (0.871 against
// 0.893 with the local estimate kept, whose split falls elsewhere).
TEST(Segmentation, DepthCameraScanIsSegmentedWithTheNoiseItsFacesShow) {
  double gain = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto camera = [seed] {
      return synth::scan_model(synth::build_model("block"), synth::turntable_views(1),
                               {.width = 240,
                                .height = 240,
                                .range_noise = 0.004,
                                .sensor = synth::SensorModel::kDepthCamera,
                                .table = true,
                                .seed = seed});
    };
    ScanStats local;
    const SegRun r = segment_scan(camera(), {}, &local);
    // With the local estimate kept (a tolerance of three of its sigmas).
    SegmentOptions fixed;
    fixed.tolerance = 3 * local.noise;
    const SegRun kept = segment_scan(camera(), fixed);
    // The noise used is 1.20-1.84 times the local estimate; under the noise at the block's depth
    // (the rays meet the faces obliquely, and the residuals are along their normals).
    EXPECT_GT(r.seg.noise, 1.15 * local.noise) << "seed " << seed;
    EXPECT_LT(r.seg.noise, 0.004 * r.scan.truth.diagonal) << "seed " << seed;
    EXPECT_LE(r.metrics.segments_per_group, kept.metrics.segments_per_group) << "seed " << seed;
    EXPECT_GE(r.metrics.mean_iou, kept.metrics.mean_iou - 0.03) << "seed " << seed;
    gain += (r.metrics.mean_iou - kept.metrics.mean_iou) / 4;
    // The report says how the noise was found: the passes here, the given tolerance there.
    EXPECT_EQ(r.seg.noise_rule.rfind(noise_factor(r.seg, local) + " times the local estimate: " +
                                         "what the faces showed after ",
                                     0),
              0u)
        << r.seg.noise_rule;
    EXPECT_NE(kept.seg.noise_rule.find("the distance tolerance was given"), std::string::npos)
        << kept.seg.noise_rule;
  }
  EXPECT_GT(gain, 0.03);
  // An ideal scanner's faces show the noise the local estimate reads: no second pass.
  ScanStats ideal;
  const SegRun i = segment_scan(
      synth::scan_model(synth::build_model("block"), synth::turntable_views(1),
                        {.width = 240, .height = 240, .range_noise = 0.004, .table = true}),
      {}, &ideal);
  EXPECT_EQ(i.seg.noise, ideal.noise);
  EXPECT_EQ(i.seg.noise_rule.rfind("the local estimate", 0), 0u) << i.seg.noise_rule;
  EXPECT_EQ(i.metrics.segments_per_group, 1.0);
}

// A warp of four noise sigmas (a depth camera's calibration error, or a part that is not quite
// flat): the passes stop where fragments of each face follow the warp within their noise, and
// only twice that noise, which the faces then still show, makes the block's faces one each. The
// floors lie between what each gives (measured: mean IoU 0.837 over seeds 1-3 with the passes
// alone, 0.922 with the doubling, whose noise is 2.6 times the local estimate against the passes'
// 1.3; the faces of seed 2 show less at twice the noise, and it keeps the passes' result, 1.4
// times the local estimate).
TEST(Segmentation, FacesFollowNoWarpTheyStillShowAtTwiceTheNoise) {
  double iou = 0;
  int whole = 0, doubled = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ScanStats local;
    const SegRun r =
        segment_scan(synth::scan_model(synth::build_model("block"), synth::turntable_views(1),
                                       {.width = 240,
                                        .height = 240,
                                        .range_noise = 0.004,
                                        .sensor = synth::SensorModel::kDepthCamera,
                                        .warp = 4,
                                        .table = true,
                                        .seed = seed}),
                     {}, &local);
    iou += r.metrics.mean_iou / 3;
    whole += r.metrics.segments_per_group == 1.0;
    doubled += r.seg.noise > 2 * local.noise;
    // The report says which, and by how much: the passes' noise doubled, or what the faces
    // showed. These scans are over twice 15,000 points, so each doubling was judged first on a
    // subsample.
    EXPECT_GT(r.scan.cloud.size(), 30000u);
    EXPECT_EQ(r.seg.noise_rule.rfind(noise_factor(r.seg, local) + " times", 0), 0u)
        << r.seg.noise_rule;
    EXPECT_EQ(r.seg.noise_rule.find("doubled") != std::string::npos, r.seg.noise > 2 * local.noise)
        << r.seg.noise_rule;
    EXPECT_EQ(r.metrics.type_accuracy, 1.0) << "seed " << seed;
    EXPECT_LT(r.seg.noise, 4 * local.noise) << "seed " << seed;
  }
  EXPECT_GT(iou, 0.88);
  EXPECT_EQ(whole, 2);
  EXPECT_EQ(doubled, 2);
}

TEST(Segmentation, EveryPointHasItsFaceAndResidual) {
  const SegRun r = segment_model("stepped_shaft", 20000, 0.002);
  ASSERT_EQ(r.seg.labels.size(), 20000u);
  ASSERT_EQ(r.seg.residuals.size(), 20000u);
  std::vector<int> count(r.seg.faces.size(), 0);
  for (std::size_t i = 0; i < r.seg.labels.size(); ++i) {
    const int l = r.seg.labels[i];
    if (l < 0) {
      EXPECT_EQ(r.seg.residuals[i], 0.0);
      continue;
    }
    ++count[l];
    ASSERT_TRUE(r.seg.faces[l].surface) << "face " << l << " has points but no surface";
    EXPECT_DOUBLE_EQ(r.seg.residuals[i],
                     signed_distance(*r.seg.faces[l].surface, r.scan.cloud.positions[i]));
  }
  for (std::size_t f = 0; f < r.seg.faces.size(); ++f) {
    EXPECT_EQ(count[f], static_cast<int>(r.seg.faces[f].points.size()));
    // About sigma on the right surface (under it, as the tolerance cuts the tails): 3 sigma fails
    // only a surface that misses its points.
    EXPECT_LT(r.seg.faces[f].rms, 3 * 0.002 * r.scan.truth.diagonal);
  }
  // The cone of the chamfer is found as a cone.
  bool cone = false;
  for (const auto& f : r.seg.faces)
    cone = cone || (f.surface && kind_of(*f.surface) == SurfaceKind::kCone);
  EXPECT_TRUE(cone);
}

// Near a tangent contact distance cannot place a point (within sqrt(2 r tolerance) of the
// contact line it is as close to the plane as to the fillet); the cut at the contact can.
TEST(Segmentation, FilletsEndAtTheirTangentLines) {
  const SegRun r = segment_model("filleted_block", 30000, 0.002);
  EXPECT_GE(r.metrics.mean_iou, 0.85);
  const SegRun slot = segment_model("slot_block", 30000, 0.002);
  EXPECT_GE(slot.metrics.mean_iou, 0.93);
}

// Every edge of the block rounded (r = 5) and every corner a sphere: the planes grow first and
// take the fillets' outer thirds, as far as their tolerance reaches; a fillet fitted on what is
// left comes out about 4 mm in radius, which would put the tangent cut short of the contact. Cut,
// refit and cut again: the fillets get their whole arcs and radii; and no cone through a corner
// and the ends of its three fillets.
TEST(Segmentation, RoundedEdgesGetTheirWholeArcs) {
  const SegRun r = segment_model("rounded_block", 60000, 0.002);
  EXPECT_GE(r.metrics.mean_iou, 0.85);
  EXPECT_GE(r.metrics.type_accuracy, 0.85);
  // A quarter arc of r = 5 under 0.14 mm noise over ~1,700 points: a radius SE of ~0.7% of r
  // (by its sagitta); 3% is four of those and far under the 20% of a 4-mm fillet.
  EXPECT_LT(r.metrics.radius_error, 0.03);
  // Every fillet, not their median: one cylinder a rounded edge, of its radius.
  int fillets = 0;
  for (const SegmentFace& f : r.seg.faces) {
    const auto* c = f.surface ? std::get_if<Cylinder>(&*f.surface) : nullptr;
    if (!c || f.points.size() < 800) continue;
    ++fillets;
    EXPECT_NEAR(c->radius, 5.0, 0.15) << f.points.size() << " points";
  }
  EXPECT_EQ(fillets, 12);
}

// Noise of 1% of the diagonal (0.7 mm on a 50-mm block, a third of the depth of its 4-mm
// chamfers): the normals over 64 neighbours still tell the chamfers from the faces beside them
// where the distances cannot. The angle tolerance must come from those 64 (the graph's 12 would
// allow 75 degrees); a seed patch straddling an edge retries at a quarter; and a chamfer the big
// planes reach within the distance tolerance is kept while its own plane explains it clearly
// better. (Before, in the benchmark: IoU 0.27, 0.39 segments per face, the chamfers taken by the
// faces beside them; now 0.77, 1.0.)
TEST(Segmentation, NoisyChamfersKeepTheirFaces) {
  const SegRun r = segment_model("chamfered_block", 100000, 0.01);
  EXPECT_GE(r.metrics.mean_iou, 0.7);
  EXPECT_GE(r.metrics.segments_per_group, 0.9);
  EXPECT_GE(r.metrics.type_accuracy, 0.85);
}

// A plate painted half red, half blue: one plane to the geometry; with the colour cue, two faces
// that meet at the colour edge.
TEST(Segmentation, ColourEdgesStopGrowthWhenAsked) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_int_distribution<int> shade(-8, 8);
  PointCloud cloud;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 120; ++j) {
      const double x = 0.5 * i + 0.1 * noise(rng), y = 0.5 * j + 0.1 * noise(rng);
      cloud.positions.emplace_back(x, y, noise(rng));
      const auto c = [&](int v) {
        return static_cast<std::uint8_t>(std::clamp(v + shade(rng), 0, 255));
      };
      cloud.colors.push_back(x < 50 ? Rgb{c(200), c(40), c(40)} : Rgb{c(40), c(40), c(200)});
    }
  const KnnIndex index(cloud.positions);
  const ScanStats stats = compute_scan_stats(cloud.positions, index);
  const Neighborhoods graph = knn_graph(cloud.positions, index, {.k = 12, .symmetric = true});
  const auto normals = estimate_normals(cloud.positions, graph);
  const Segmentation plain = segment_by_fitting(cloud, graph, normals, stats);
  ASSERT_EQ(plain.faces.size(), 1u);
  SegmentOptions opt;
  opt.use_color = true;
  const Segmentation coloured = segment_by_fitting(cloud, graph, normals, stats, opt);
  ASSERT_EQ(coloured.faces.size(), 2u);
  std::size_t right = 0, assigned = 0;
  for (const SegmentFace& f : coloured.faces) {
    ASSERT_TRUE(f.surface);
    EXPECT_EQ(kind_of(*f.surface), SurfaceKind::kPlane);
    std::size_t left = 0;
    for (PointId i : f.points) left += cloud.positions[i].x() < 50;
    right += std::max(left, f.points.size() - left);
    assigned += f.points.size();
  }
  // A regression floor (measured above it here), not a geometric bound. Below: the colours differ
  // by 160 against shades of 8 and x jitters by 0.005, so 1% allows two columns across the edge.
  EXPECT_GT(assigned, cloud.size() * 97 / 100);
  EXPECT_GT(right, assigned * 99 / 100);  // each face on its side of the colour edge
}

TEST(Segmentation, RandomWalkHasNoSurfacesAndEndsInItsTimeLimit) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0, 1);
  PointCloud c;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < 20000; ++i) {
    p += draw_vector(g, rng);
    c.positions.push_back(p);
  }
  const KnnIndex index(c.positions);
  const ScanStats stats = compute_scan_stats(c.positions, index);
  const Neighborhoods graph = knn_graph(c.positions, index, {.k = 12, .symmetric = true});
  SegmentOptions opt;
  opt.time_limit_s = 5;
  const auto t0 = std::chrono::steady_clock::now();
  const Segmentation s =
      segment_by_fitting(c, graph, estimate_normals(c.positions, graph), stats, opt);
  // Twice the limit: room for the work after the limit cuts in, on a loaded machine.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
  // Hardly any point on an engineering surface; most of the walk in unknown regions.
  std::size_t on_surface = 0, unknown = 0;
  for (int l : s.labels) {
    if (l < 0) continue;
    (s.faces[l].surface ? on_surface : unknown) += 1;
  }
  EXPECT_LT(on_surface, c.size() / 5) << s.faces.size() << " faces";
  EXPECT_GT(unknown, c.size() / 2);
}

// The coarse route with an unknown region touching a face: the region is carried to every point
// and the face's boundary settles beside it (a Kinect scene's clutter on a table crashed here:
// the boundary pass read the unknown region's absent surface).
TEST(Segmentation, CoarseRouteKeepsUnknownRegionsBesideFaces) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud c;
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 120; ++j) c.positions.emplace_back(i, j, 0);  // a plane, spacing 1
  const std::size_t plane = c.positions.size();
  for (int k = 0; k < 8000; ++k)  // a cloud filling a box that stands on the plane
    c.positions.push_back(Eigen::Vector3d(50, 50, 0.5) + 20 * draw_vector(u, rng));
  const KnnIndex index(c.positions);
  const ScanStats stats = compute_scan_stats(c.positions, index);
  const Neighborhoods graph = knn_graph(c.positions, index, {.k = 12, .symmetric = true});
  SegmentOptions opt;
  opt.coarse_points = 4000;  // 22,400 points: the coarse route
  const Segmentation s =
      segment_by_fitting(c, graph, estimate_normals(c.positions, graph), stats, opt);
  std::map<int, std::size_t> plane_faces;
  std::size_t unknown = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const int l = s.labels[i];
    if (l < 0) continue;
    if (i < plane && s.faces[l].surface) ++plane_faces[l];
    if (i >= plane && !s.faces[l].surface) ++unknown;
  }
  ASSERT_FALSE(plane_faces.empty());
  const auto largest =
      std::max_element(plane_faces.begin(), plane_faces.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  EXPECT_EQ(kind_of(*s.faces[largest->first].surface), SurfaceKind::kPlane);
  // The box stands on 20 x 20 of the 120 x 120 plane (2.8% of its points); 90% leaves the rest
  // for the box's edge. Most of the box's cloud unknown: a regression floor, not derived.
  EXPECT_GT(largest->second, plane * 9 / 10);  // the plane but the points under the box's edge
  EXPECT_GT(unknown, (c.size() - plane) / 2);
}

TEST(Segmentation, Deterministic) {
  const SegRun a = segment_model("flange", 20000, 0.002);
  const SegRun b = segment_model("flange", 20000, 0.002);
  EXPECT_EQ(a.seg.labels, b.seg.labels);
}

}  // namespace
}  // namespace c2c
