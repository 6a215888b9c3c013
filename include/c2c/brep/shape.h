// Shape: an OpenCASCADE B-rep (solid, shell or compound) behind a pimpl, so OCCT types stay
// inside brep/ and export/; with the topology counts and checks the report and tests need.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace c2c {

struct ShapeSummary {
  int solids = 0;
  int shells = 0;
  int faces = 0;
  int edges = 0;
  int vertices = 0;
  bool closed = false;  // every shell is closed
  bool valid = false;   // BRepCheck_Analyzer accepts it
  double area = 0;
  double volume = 0;  // of the solids (0 for open shells)
  // The largest edge or vertex tolerance: the faces meet, and the shape is exact, only to this.
  double tolerance = 0;
};

class Shape {
 public:
  Shape();
  ~Shape();
  Shape(const Shape&);
  Shape& operator=(const Shape&);
  Shape(Shape&&) noexcept;
  Shape& operator=(Shape&&) noexcept;

  bool is_null() const;
  ShapeSummary summary() const;

  struct Impl;  // holds the TopoDS_Shape; defined in src/brep/occt_shape.h
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// The shape scaled by `factor` about the origin (exact: analytic surfaces stay analytic).
Shape scaled_shape(const Shape& shape, double factor);

// One compound of the parts (null ones left out), in order: its children are the parts as given.
Shape compound_of(const std::vector<Shape>& parts);

// Reads a STEP, IGES or BREP model (by extension), with STEP/IGES coordinates converted to
// `unit` (MM, M, INCH, ...; a BREP file has none). Throws c2c::Error naming the file on failure:
// kFileNotFound, or kFormat for a file the reader refuses, crashes on or reads for more than five
// minutes (the reader runs in a child process).
Shape read_cad(const std::filesystem::path& path, const std::string& unit = "MM");

// The summary of the model in the file, read and checked in a child process, as a CAD program
// reading the file would find it; the same errors as read_cad.
ShapeSummary read_cad_summary(const std::filesystem::path& path, const std::string& unit = "MM");

}  // namespace c2c
