// The inside of c2c::Shape, for the modules that use OpenCASCADE (brep, export, synth) only.
#pragma once

#include <TopoDS_Compound.hxx>
#include <TopoDS_Shape.hxx>

#include "c2c/brep/shape.h"

namespace c2c {

struct Shape::Impl {
  TopoDS_Shape shape;
};

Shape make_shape(const TopoDS_Shape& s);

// The solids of s in one compound: what its volume is of (faces outside a solid, as a scene's
// open objects have, bound none; BRepGProp would count their signed volume).
TopoDS_Compound solids_of(const TopoDS_Shape& s);

// OCCT's translators print statistics to stdout; cloud2cad's output is its own. Keeps only
// failures (idempotent, thread-safe). Called by every brep/export entry point.
void silence_occt_messages();

}  // namespace c2c
