#include "c2c/synth/scene_model.h"

#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Compound.hxx>
#include <algorithm>
#include <gp_Trsf.hxx>

#include "c2c/core/error.h"
#include "c2c/synth/model_library.h"
#include "occt_shape.h"

namespace c2c::synth {

namespace {

Bnd_Box box_of(const TopoDS_Shape& s) {
  Bnd_Box b;
  BRepBndLib::AddOptimal(s, b, Standard_False);
  return b;
}

}  // namespace

SceneModel build_scene(const std::vector<std::string>& names, double gap) {
  if (names.empty()) throw Error(ErrorCode::kInput, "a scene needs at least one part");
  std::vector<TopoDS_Shape> shapes;
  double diagonal = 0;
  for (const std::string& name : names) {
    shapes.push_back(build_model(name).impl().shape);
    diagonal = std::max(diagonal, std::sqrt(box_of(shapes.back()).SquareExtent()));
  }
  SceneModel out;
  TopoDS_Compound all;
  BRep_Builder builder;
  builder.MakeCompound(all);
  double x = 0;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    double x0, y0, z0, x1, y1, z1;
    box_of(shapes[k]).Get(x0, y0, z0, x1, y1, z1);
    gp_Trsf t;
    t.SetTranslation(gp_Vec(x - x0, -(y0 + y1) / 2, -z0));
    const TopoDS_Shape placed = BRepBuilderAPI_Transform(shapes[k], t, Standard_True).Shape();
    x += (x1 - x0) + gap * diagonal;
    builder.Add(all, placed);
    out.parts.push_back(make_shape(placed));
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(placed, TopAbs_FACE, faces);
    out.part_of_face.insert(out.part_of_face.end(), faces.Extent(), static_cast<int>(k));
  }
  out.shape = make_shape(all);
  return out;
}

}  // namespace c2c::synth
