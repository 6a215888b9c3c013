#include "c2c/brep/tessellation.h"

#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Poly_Polygon3D.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>

#include "c2c/core/error.h"
#include "occt_shape.h"

namespace c2c {

namespace {

Eigen::Vector3d vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

// The edge's polyline: from the triangulation of one of its faces, else its own 3D polygon.
std::vector<Eigen::Vector3d> edge_polyline(const TopoDS_Edge& edge, const TopoDS_Face& face) {
  std::vector<Eigen::Vector3d> out;
  TopLoc_Location floc;
  const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, floc);
  if (!tri.IsNull()) {
    TopLoc_Location eloc;
    const Handle(Poly_PolygonOnTriangulation) poly =
        BRep_Tool::PolygonOnTriangulation(edge, tri, eloc);
    if (!poly.IsNull()) {
      for (int i = 1; i <= poly->NbNodes(); ++i)
        out.push_back(vec(tri->Node(poly->Node(i)).Transformed(eloc.Transformation()).XYZ()));
      return out;
    }
  }
  TopLoc_Location loc;
  const Handle(Poly_Polygon3D) p3 = BRep_Tool::Polygon3D(edge, loc);
  if (!p3.IsNull())
    for (int i = 1; i <= p3->NbNodes(); ++i)
      out.push_back(vec(p3->Nodes()(i).Transformed(loc.Transformation()).XYZ()));
  return out;
}

bool free_boundary(const TopoDS_Edge& edge, const TopoDS_Face& face) {
  int uses = 0;
  for (TopExp_Explorer x(face, TopAbs_EDGE); x.More(); x.Next())
    if (x.Current().IsSame(edge)) {
      const TopAbs_Orientation o = x.Current().Orientation();
      if (o == TopAbs_INTERNAL || o == TopAbs_EXTERNAL) return false;
      ++uses;
    }
  return uses == 1;
}

}  // namespace

ShapeMesh tessellate(const Shape& shape, double deflection) {
  silence_occt_messages();
  ShapeMesh mesh;
  const TopoDS_Shape& s = shape.impl().shape;
  if (s.IsNull()) return mesh;
  try {
    if (deflection <= 0) {
      Bnd_Box box;
      BRepBndLib::Add(s, box);
      deflection = 1e-3 * (box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent()));
    }
    BRepMesh_IncrementalMesh mesher(s, deflection, Standard_False, 0.35);
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(s, TopAbs_FACE, faces);
    mesh.faces = faces.Extent();
    for (int f = 1; f <= faces.Extent(); ++f) {
      const TopoDS_Face& face = TopoDS::Face(faces(f));
      TopLoc_Location loc;
      const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
      if (tri.IsNull()) continue;
      if (!tri->HasNormals()) tri->ComputeNormals();
      const gp_Trsf& t = loc.Transformation();
      const bool reversed = face.Orientation() == TopAbs_REVERSED;
      const int base = static_cast<int>(mesh.vertices.size());
      for (int i = 1; i <= tri->NbNodes(); ++i) {
        mesh.vertices.push_back(vec(tri->Node(i).Transformed(t).XYZ()));
        gp_Dir n = tri->Normal(i).Transformed(t);
        if (reversed) n.Reverse();
        mesh.normals.push_back(vec(n.XYZ()));
      }
      for (int i = 1; i <= tri->NbTriangles(); ++i) {
        int a, b, c;
        tri->Triangle(i).Get(a, b, c);
        if (reversed) std::swap(b, c);
        mesh.triangles.push_back({base + a - 1, base + b - 1, base + c - 1});
        mesh.triangle_face.push_back(f - 1);
      }
    }
    TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
    TopExp::MapShapesAndAncestors(s, TopAbs_EDGE, TopAbs_FACE, edge_faces);
    for (int e = 1; e <= edge_faces.Extent(); ++e) {
      const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(e));
      if (BRep_Tool::Degenerated(edge) || edge_faces(e).IsEmpty()) continue;
      MeshEdge me;
      for (const TopoDS_Shape& f : edge_faces(e)) {
        const int id = faces.FindIndex(f) - 1;
        if (me.face_a < 0)
          me.face_a = id;
        else if (id != me.face_a && me.face_b < 0)
          me.face_b = id;
      }
      // A seam, or an edge left inside a face, bounds one face on both sides: not an edge
      // anyone draws; a free boundary occurs once in its face.
      if (me.face_b < 0 && !free_boundary(edge, TopoDS::Face(edge_faces(e).First()))) continue;
      me.points = edge_polyline(edge, TopoDS::Face(edge_faces(e).First()));
      if (me.points.size() >= 2) mesh.edges.push_back(std::move(me));
    }
    BRepTools::Clean(s);
  } catch (const Standard_Failure& f) {
    throw Error(ErrorCode::kInternal,
                std::string("tessellating the model failed: ") + f.GetMessageString());
  }
  return mesh;
}

}  // namespace c2c
