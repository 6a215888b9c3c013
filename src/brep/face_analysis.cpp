#include "c2c/brep/face_analysis.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <Eigen/Geometry>
#include <GProp_GProps.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <gp_Cone.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Pln.hxx>
#include <gp_Sphere.hxx>
#include <gp_Torus.hxx>
#include <set>

#include "c2c/core/union_find.h"
#include "occt_shape.h"

namespace c2c {

namespace {

Eigen::Vector3d vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

std::optional<Surface> analytic_surface(const TopoDS_Face& face) {
  BRepAdaptor_Surface ad(face, Standard_True);
  const bool reversed = face.Orientation() == TopAbs_REVERSED;
  switch (ad.GetType()) {
    case GeomAbs_Plane: {
      const gp_Pln p = ad.Plane();
      Eigen::Vector3d n = vec(p.Axis().Direction().XYZ());
      if (reversed != !p.Direct()) n = -n;  // outward
      return Plane{vec(p.Location().XYZ()), n};
    }
    case GeomAbs_Cylinder: {
      const gp_Cylinder c = ad.Cylinder();
      return Cylinder{vec(c.Location().XYZ()), vec(c.Axis().Direction().XYZ()), c.Radius()};
    }
    case GeomAbs_Sphere: {
      const gp_Sphere s = ad.Sphere();
      return Sphere{vec(s.Location().XYZ()), s.Radius()};
    }
    case GeomAbs_Cone: {
      const gp_Cone k = ad.Cone();
      Eigen::Vector3d a = vec(k.Axis().Direction().XYZ());
      if (k.SemiAngle() < 0) a = -a;
      const Eigen::Vector3d apex = vec(k.Apex().XYZ());
      // The face's nappe: the side of the apex its middle lies on.
      double u0, u1, v0, v1;
      BRepTools::UVBounds(face, u0, u1, v0, v1);
      const Eigen::Vector3d mid = vec(ad.Value((u0 + u1) / 2, (v0 + v1) / 2).XYZ());
      if ((mid - apex).dot(a) < 0) a = -a;
      return Cone{apex, a, std::abs(k.SemiAngle())};
    }
    case GeomAbs_Torus: {
      const gp_Torus t = ad.Torus();
      return Torus{vec(t.Location().XYZ()), vec(t.Axis().Direction().XYZ()), t.MajorRadius(),
                   t.MinorRadius()};
    }
    default:
      return std::nullopt;
  }
}

bool parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool oriented) {
  return a.cross(b).norm() < 1e-6 && (!oriented || a.dot(b) > 0);
}

double line_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                     const Eigen::Vector3d& dir) {
  const Eigen::Vector3d w = p - q;
  return (w - w.dot(dir) * dir).norm();
}

bool same_surface(const Surface& a, const Surface& b, double tol) {
  if (a.index() != b.index()) return false;
  return std::visit(
      [&](const auto& x) -> bool {
        using T = std::decay_t<decltype(x)>;
        const T& y = std::get<T>(b);
        if constexpr (std::is_same_v<T, Plane>) {
          return parallel(x.normal, y.normal, false) &&
                 std::abs(y.normal.dot(x.point - y.point)) < tol;
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return (x.center - y.center).norm() < tol && std::abs(x.radius - y.radius) < tol;
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return parallel(x.axis_dir, y.axis_dir, false) &&
                 line_distance(x.axis_point, y.axis_point, y.axis_dir) < tol &&
                 std::abs(x.radius - y.radius) < tol;
        } else if constexpr (std::is_same_v<T, Cone>) {
          return parallel(x.axis_dir, y.axis_dir, true) && (x.apex - y.apex).norm() < tol &&
                 std::abs(x.half_angle - y.half_angle) < 1e-6;
        } else if constexpr (std::is_same_v<T, Torus>) {
          return parallel(x.axis_dir, y.axis_dir, false) && (x.center - y.center).norm() < tol &&
                 std::abs(x.major_radius - y.major_radius) < tol &&
                 std::abs(x.minor_radius - y.minor_radius) < tol;
        } else {
          return false;  // free-form faces are not grouped
        }
      },
      a);
}

}  // namespace

std::vector<FaceInfo> analyze_faces(const Shape& shape, double tolerance) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape.impl().shape, TopAbs_FACE, faces);
  std::vector<FaceInfo> out(faces.Extent());
  for (int i = 1; i <= faces.Extent(); ++i) {
    const TopoDS_Face& f = TopoDS::Face(faces(i));
    FaceInfo& info = out[i - 1];
    info.id = i - 1;
    info.surface = analytic_surface(f);
    GProp_GProps props;
    BRepGProp::SurfaceProperties(f, props);
    info.area = props.Mass();
  }
  // Groups: union of faces on the same surface; a group is named by its smallest face id.
  UnionFind groups(out.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = i + 1; j < out.size(); ++j)
      if (out[i].surface && out[j].surface &&
          same_surface(*out[i].surface, *out[j].surface, tolerance))
        groups.join(static_cast<int>(j), static_cast<int>(i));
  for (FaceInfo& f : out) f.group = groups.find(f.id);
  return out;
}

std::vector<std::pair<int, int>> face_adjacency(const Shape& shape) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape.impl().shape, TopAbs_FACE, faces);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndAncestors(shape.impl().shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  std::set<std::pair<int, int>> pairs;
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    std::vector<int> ids;
    for (const TopoDS_Shape& f : edge_faces(e)) ids.push_back(faces.FindIndex(f) - 1);
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = i + 1; j < ids.size(); ++j)
        if (ids[i] != ids[j] && ids[i] >= 0 && ids[j] >= 0)
          pairs.insert({std::min(ids[i], ids[j]), std::max(ids[i], ids[j])});
  }
  return {pairs.begin(), pairs.end()};
}

}  // namespace c2c
