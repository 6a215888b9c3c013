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

// The largest tolerance of s's edges and vertices: its faces meet, and it is exact, to this.
double largest_tolerance(const TopoDS_Shape& s);

// The relative accuracy asked of each face's integral in the areas and volumes reported
// (BRepGProp's adaptive integration, which takes 0.01-0.16 s on the scans' solids). Its default
// fixed-order Gauss rule missed a real scene's solid with a torus face by 1.6e-4 of its volume, and
// the same solid read back from STEP by another amount: the report and the file disagreed.
constexpr double kMassPrecision = 1e-7;

// OCCT's translators print statistics to stdout; cloud2cad's output is its own. Keeps only
// failures (idempotent, thread-safe). Called by every brep/export entry point.
void silence_occt_messages();

}  // namespace c2c
