#include "model_truth.h"

#include <BRepBndLib.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <GProp_GProps.hxx>
#include <cmath>

#include "c2c/core/error.h"
#include "occt_shape.h"

namespace c2c::synth::detail {

GroundTruth model_truth(const Shape& model, Bnd_Box& box) {
  silence_occt_messages();
  const TopoDS_Shape& shape = model.impl().shape;
  GroundTruth gt;
  gt.faces = analyze_faces(model);
  if (gt.faces.empty()) throw Error(ErrorCode::kInput, "the model has no faces to scan");
  BRepTools::Clean(shape);  // a mesh made earlier would change the tessellation and the box
  BRepBndLib::AddOptimal(shape, box, /*useTriangulation=*/Standard_False,
                         /*useShapeTolerance=*/Standard_False);
  gt.diagonal = std::sqrt(box.SquareExtent());
  GProp_GProps vol, area;
  BRepGProp::VolumeProperties(shape, vol, kMassPrecision);
  BRepGProp::SurfaceProperties(shape, area, kMassPrecision);
  gt.volume = vol.Mass();
  gt.area = area.Mass();
  return gt;
}

}  // namespace c2c::synth::detail
