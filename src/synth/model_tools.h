// Internal to synth: the OCCT building blocks the library's parts share (model_library.cpp,
// free_form_models.cpp, complex_models.cpp); defined in model_library.cpp.
#pragma once

#include <TopoDS_Edge.hxx>
#include <TopoDS_Shape.hxx>
#include <functional>
#include <gp_Ax2.hxx>
#include <vector>

namespace c2c::synth::detail {

// The faces of one surface merged (the booleans leave them split).
TopoDS_Shape clean(const TopoDS_Shape& s);

// The frame at (x, y, z) whose axis is +z.
gp_Ax2 axis_z(double x, double y, double z);

// Straight edges of s whose direction is parallel to d (|cos| > 0.999) and whose midpoint passes
// `where` (all straight edges when where is empty).
std::vector<TopoDS_Edge> straight_edges(const TopoDS_Shape& s, const gp_Dir& d,
                                        const std::function<bool(const gp_Pnt&)>& where = {});

}  // namespace c2c::synth::detail
