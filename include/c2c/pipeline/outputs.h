// The files of a conversion, as `cloud2cad convert` and the Python module's Result.write write
// them: the model (STEP/IGES/BREP/STL, its faces named by face id and kind; a scene's objects
// the parts of an assembly, object-1, object-2, ...), the labels, the objects' labels, the
// points with face id and residual (PLY), report.json and the HTML report. Each file is written
// whole or not at all (io/atomic_file.h); the caller checks beforehand that none overwrites
// what it should not (io::check_outputs).
#pragma once

#include <filesystem>

#include "c2c/core/point_cloud.h"
#include "c2c/core/progress.h"
#include "c2c/io/length_unit.h"
#include "c2c/pipeline/convert.h"
#include "c2c/report/conversion_report.h"
#include "c2c/report/html_report.h"

namespace c2c {

struct ConversionFiles {
  std::filesystem::path model, labels, report, segments_ply, html;  // empty: not written
  // One integer per input point (per pixel of an organised scan, missing returns included): its
  // object, -1 on the support, -2 neither; every point of a scan without a scene is object 0.
  std::filesystem::path object_labels;
  std::size_t html_points = report::HtmlOptions{}.max_points;
};

// Writes the files named in `files` for the conversion `r` of `cloud` (read from `scan`, empty
// for points that came from memory) and returns the report they record: the time the model's
// export took joins the timings, and where more scanning would help (rescan) is filled in when
// report.json or the HTML report is written.
report::ConversionReport write_conversion(const PointCloud& cloud, const ConvertResult& r,
                                          const io::LengthUnit& unit,
                                          const std::filesystem::path& scan,
                                          const ConversionFiles& files,
                                          const ProgressFn& progress = {});

// A CAD program reads the file, not the shape in memory. For a closed `solid` written to a STEP,
// IGES or BREP `model` file (in `unit`): records what the file read back holds, and calls the
// solid not valid, saying why in its note, unless the file holds as many solids as were built,
// valid, of the same volume.
void check_read_back(const std::filesystem::path& model, const std::string& unit,
                     report::SolidReport& solid);

}  // namespace c2c
