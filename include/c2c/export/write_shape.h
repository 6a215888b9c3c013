// Writes a Shape as STEP AP214 (.step/.stp, through XDE: faces named and coloured by kind), IGES
// (.iges/.igs), BREP (.brep) or STL (.stl), chosen by the extension, through a temporary file so
// that no partial file is ever left.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "c2c/brep/shape.h"
#include "c2c/core/progress.h"

namespace c2c {

enum class CadFormat { kStep, kIges, kBrep, kStl };

// Throws c2c::Error(kUsage) for an extension that names no supported format.
CadFormat cad_format_from_extension(const std::filesystem::path& path);

struct WriteShapeOptions {
  // Length unit the coordinates are in, written into STEP/IGES headers ("MM", "M", "INCH", ...).
  std::string unit = "MM";
  double stl_deflection = 0;  // STL tessellation tolerance; 0 means 0.1% of the diagonal
  // STEP: face names, in the shape's face order (TopExp::MapShapes); default "<kind> <index>".
  // Faces are coloured by surface kind.
  std::vector<std::string> face_names;
  // STEP: names of the parts of a compound (its children, in order), written as an assembly of
  // named parts; empty, or not one per child: one unnamed shape.
  std::vector<std::string> part_names;
};

// Reports the translation to `progress` as stage "writing".
void write_shape(const std::filesystem::path& path, const Shape& shape,
                 const WriteShapeOptions& options = {}, const ProgressFn& progress = {});

}  // namespace c2c
