// A closed solid from fitted surfaces and their oriented points: the route of ARCHITECTURE.md.
// Every surface is extended beyond its points, BOPAlgo_MakerVolume splits space into the cells
// they enclose, each cell is labelled inside or outside by a minimum cut that weighs the oriented
// point evidence on the cells' faces against boundary area that no point supports, and the
// boundary of the inside cells, its pieces of one surface merged into one face each, is the solid.
// Exact edges and vertices (tangent contacts included) come out of the boolean.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "c2c/brep/shape.h"
#include "c2c/fit/surface.h"

namespace c2c {

// A surface and its oriented points; a face without points is a candidate the scan did not see
// (a closing plane): it spans the scan's bounding box, and any of it the solid keeps is inferred.
struct SolidFace {
  Surface surface;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // unit, pointing out of the material
  // The part rests on this face (a table under it): no point can see its area, which therefore
  // costs the labelling nothing where the solid's boundary runs on it.
  bool contact = false;
};

struct SolidOptions {
  double density = 0;  // scan points per unit area (required)
  // extension of each surface beyond its points, at most: default 15% of the diagonal (a face
  // reaches the larger of half its points' extent and 10 point spacings, when that is less)
  double margin = 0;
  bool span_box = false;         // extend every surface over the scan's whole bounding box too
  double time_limit_s = 60;      // the boolean gives up past it (0: none)
  double fix_time_limit_s = 30;  // ShapeFix's repair of an invalid construction gives up past it
  std::size_t max_points_per_face = 1500;  // evidence is gathered on an even subsample
  double min_support = 0.2;  // a face piece with fewer points than this fraction of its expected
                             // count is unsupported
};

enum class EdgeKind { kExact, kTangent, kApproximate };
std::string edge_kind_name(EdgeKind k);  // "exact", "tangent", "approximate"

struct SolidResultFace {
  int source = -1;  // index of the SolidFace it lies on
  double area = 0;
  double support = 0;     // points found on it / points its area would hold
  bool inferred = false;  // no point evidence: the solid needs it, the scan did not see it
};

struct SolidEdge {
  int face_a = -1, face_b = -1;  // SolidFace indices (equal for a seam)
  EdgeKind kind = EdgeKind::kExact;
  double length = 0;
};

struct MassProperties {
  double volume = 0, area = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();   // about the centroid, unit density
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();  // columns, in the moments' order
};

struct SolidResult {
  Shape shape;  // the solid (a compound when the inside cells form several), or null
  bool closed = false;
  // BRepCheck_Analyzer accepts it, and its edges meet within the point spacing the density
  // implies (1 / sqrt(density): about twice the median nearest-neighbour spacing at convert's)
  bool valid = false;
  std::string repair;  // what the repair changed, or why the construction is not valid; or empty
  std::string note;    // why no solid was made, when none was
  int cells = 0, inside_cells = 0;
  double explained = 0;    // fraction of the faces' points that lie on the solid's boundary
  int flipped_faces = 0;   // faces whose normals the labelling read reversed
  int dropped_bodies = 0;  // bodies of inside cells apart from the part's (a part is one body)
  std::vector<SolidResultFace> faces;
  std::vector<SolidEdge> edges;
  MassProperties mass;
};

// Throws c2c::Error(kInternal) only on OCCT failures that leave nothing to report; a scan that
// supports no closed cell gives a result with a null shape and the reason in note.
SolidResult build_solid(const std::vector<SolidFace>& faces, const SolidOptions& options);

// Mass properties of any shape: volume terms are 0 without solids.
MassProperties mass_properties(const Shape& shape);

}  // namespace c2c
