// Internal to synth: the library's parts with free-form (B-spline) faces (issue 22), built with
// OpenCASCADE: smooth height fields fitted to a grid (GeomAPI_PointsToBSplineSurface) cutting
// prismatic stock, a lofted shoulder, a variable-radius blend and a swept duct. Millimetres.
#pragma once

#include <TopoDS_Shape.hxx>

namespace c2c::synth::detail {

TopoDS_Shape panel();           // 80 x 60 block under a swelling B-spline top
TopoDS_Shape knob();            // cylinder r 15 under a B-spline cap
TopoDS_Shape bottle();          // body, lofted (B-spline) shoulder, neck
TopoDS_Shape blade();           // twisted, cambered slab between two B-spline sheets
TopoDS_Shape variable_blend();  // block with one edge rounded from radius 4 to 12
TopoDS_Shape duct();            // solid tube r 10 swept along a bent spine

}  // namespace c2c::synth::detail
