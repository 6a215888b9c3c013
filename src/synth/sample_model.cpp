#include "c2c/synth/sample_model.h"

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Eigen/Geometry>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <memory>
#include <random>

#include "c2c/core/draws.h"
#include "c2c/core/error.h"
#include "model_truth.h"
#include "occt_shape.h"

namespace c2c::synth {

namespace {

struct Tri {
  Eigen::Vector3d a, b, c;  // counter-clockwise seen from outside
  int face;
};

Eigen::Vector3d vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }

// The exact foot point and outward normal on face f of the sample p (near the face). A face of
// no analytic kind is projected with `proj`, set up on its surface once: building the projector's
// sample grid for every point took 60% of a B-spline part's sampling.
std::pair<Eigen::Vector3d, Eigen::Vector3d> on_face(
    const FaceInfo& info, const TopoDS_Face& f, std::unique_ptr<GeomAPI_ProjectPointOnSurf>& proj,
    const Eigen::Vector3d& p, const Eigen::Vector3d& outward) {
  Eigen::Vector3d q = p, n = outward;
  if (info.surface) {
    q = project(*info.surface, p);
    n = surface_normal(*info.surface, q);
  } else {
    Handle(Geom_Surface) s = BRep_Tool::Surface(f);
    if (!proj) {
      double u0, u1, v0, v1;
      s->Bounds(u0, u1, v0, v1);
      proj = std::make_unique<GeomAPI_ProjectPointOnSurf>();
      proj->Init(s, u0, u1, v0, v1, Precision::Confusion());  // as the one-point constructor
    }
    proj->Perform(gp_Pnt(p.x(), p.y(), p.z()));
    if (proj->IsDone() && proj->NbPoints() > 0) {
      double u, v;
      proj->LowerDistanceParameters(u, v);
      GeomLProp_SLProps props(s, u, v, 1, 1e-9);
      q = vec(proj->NearestPoint());
      if (props.IsNormalDefined())
        n = Eigen::Vector3d(props.Normal().X(), props.Normal().Y(), props.Normal().Z());
    }
  }
  if (n.dot(outward) < 0) n = -n;
  return {q, n.normalized()};
}

}  // namespace

ModelScan sample_model(const Shape& model, const ModelSampleOptions& options) {
  const TopoDS_Shape& shape = model.impl().shape;
  ModelScan scan;
  GroundTruth& gt = scan.truth;
  try {
    Bnd_Box box;
    gt = detail::model_truth(model, box);

    // Tessellate finely, sample the triangles by area, project onto the exact faces, and reject
    // the few samples that the chords of curved boundaries put outside their trimmed face.
    BRepMesh_IncrementalMesh mesher(shape, 1e-3 * gt.diagonal, Standard_False, 0.1);
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(shape, TopAbs_FACE, faces);
    std::vector<Tri> tris;
    std::vector<double> cumulative;
    double total = 0;
    for (int i = 1; i <= faces.Extent(); ++i) {
      const TopoDS_Face& f = TopoDS::Face(faces(i));
      TopLoc_Location loc;
      Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(f, loc);
      if (t.IsNull()) continue;
      const bool reversed = f.Orientation() == TopAbs_REVERSED;
      for (int k = 1; k <= t->NbTriangles(); ++k) {
        int n1, n2, n3;
        t->Triangle(k).Get(n1, n2, n3);
        if (reversed) std::swap(n2, n3);
        Tri tri{vec(t->Node(n1).Transformed(loc.Transformation())),
                vec(t->Node(n2).Transformed(loc.Transformation())),
                vec(t->Node(n3).Transformed(loc.Transformation())), i - 1};
        const double a = 0.5 * (tri.b - tri.a).cross(tri.c - tri.a).norm();
        if (!(a > 0)) continue;
        tris.push_back(tri);
        total += a;
        cumulative.push_back(total);
      }
    }
    if (tris.empty()) throw Error(ErrorCode::kInput, "the model could not be tessellated");

    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> g(0,
                                       1);  // scaled where drawn: a sigma of 0 is no distribution
    const double sigma = options.noise * gt.diagonal;
    const std::size_t n_out =
        static_cast<std::size_t>(std::llround(options.outliers * options.points));
    const std::size_t n_in = options.points - std::min(n_out, options.points);
    PointCloud& cloud = scan.cloud;
    cloud.positions.reserve(options.points);
    cloud.normals.reserve(options.points);
    std::vector<std::unique_ptr<ShapeAnalysis_Surface>> uv_of(faces.Extent());
    std::vector<std::unique_ptr<BRepTopAdaptor_FClass2d>> classifier(faces.Extent());
    std::vector<std::unique_ptr<GeomAPI_ProjectPointOnSurf>> projector(faces.Extent());
    const double tol = 1e-7 * gt.diagonal;
    auto inside_face = [&](int f, const Eigen::Vector3d& q) {
      if (!uv_of[f]) {
        const TopoDS_Face& face = TopoDS::Face(faces(f + 1));
        uv_of[f] = std::make_unique<ShapeAnalysis_Surface>(BRep_Tool::Surface(face));
        classifier[f] = std::make_unique<BRepTopAdaptor_FClass2d>(face, tol);
      }
      const gp_Pnt2d uv = uv_of[f]->ValueOfUV(gp_Pnt(q.x(), q.y(), q.z()), tol);
      return classifier[f]->Perform(uv) != TopAbs_OUT;
    };
    for (std::size_t s = 0; s < n_in;) {
      const std::size_t k = std::min<std::size_t>(
          std::upper_bound(cumulative.begin(), cumulative.end(), u(rng) * total) -
              cumulative.begin(),
          tris.size() - 1);
      const Tri& t = tris[k];
      double r1 = u(rng), r2 = u(rng);
      if (r1 + r2 > 1) {
        r1 = 1 - r1;
        r2 = 1 - r2;
      }
      const Eigen::Vector3d p = t.a + r1 * (t.b - t.a) + r2 * (t.c - t.a);
      const Eigen::Vector3d outward = (t.b - t.a).cross(t.c - t.a).normalized();
      const auto [q, n] =
          on_face(gt.faces[t.face], TopoDS::Face(faces(t.face + 1)), projector[t.face], p, outward);
      if (!inside_face(t.face, q)) continue;
      ++s;
      const Eigen::Vector3d noise = sigma * draw_vector(g, rng);
      cloud.positions.push_back(options.noise > 0 ? Eigen::Vector3d(q + noise) : q);
      cloud.normals.push_back(n);
      gt.face.push_back(t.face);
      gt.group.push_back(gt.faces[t.face].group);
    }
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    const Eigen::Vector3d lo(x0, y0, z0), hi(x1, y1, z1), pad = 0.05 * (hi - lo);
    for (std::size_t s = 0; s < n_out; ++s) {
      const Eigen::Vector3d r = draw_vector(u, rng);
      cloud.positions.push_back((lo - pad).array() + r.array() * (hi - lo + 2 * pad).array());
      cloud.normals.push_back(Eigen::Vector3d::UnitZ());
      gt.face.push_back(-1);
      gt.group.push_back(-1);
    }
    // Shuffle points and labels together.
    std::vector<std::size_t> order(cloud.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    PointCloud shuffled;
    GroundTruth labels;
    for (std::size_t i : order) {
      shuffled.positions.push_back(cloud.positions[i]);
      shuffled.normals.push_back(cloud.normals[i]);
      labels.face.push_back(gt.face[i]);
      labels.group.push_back(gt.group[i]);
    }
    scan.cloud = std::move(shuffled);
    gt.face = std::move(labels.face);
    gt.group = std::move(labels.group);
  } catch (const Standard_Failure& f) {
    throw Error(ErrorCode::kInternal,
                std::string("sampling: OpenCASCADE failed: ") + f.GetMessageString());
  }
  return scan;
}

}  // namespace c2c::synth
