c2c_module(core
  SOURCES core/error.cpp core/point_cloud.cpp core/base64.cpp core/json_field.cpp core/palette.cpp
          core/convex_hull.cpp
  PUBLIC_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)

c2c_module(io
  SOURCES io/file_buffer.cpp io/cloud_edit.cpp io/read_scan.cpp io/ply_reader.cpp
          io/pcd_reader.cpp io/xyz_reader.cpp io/off_reader.cpp io/obj_reader.cpp
          io/stl_reader.cpp io/write_ply.cpp io/atomic_file.cpp io/labels_file.cpp
          io/length_unit.cpp io/las_reader.cpp
  PUBLIC_DEPS c2c::core
  PRIVATE_DEPS liblzf::liblzf)

c2c_module(neigh
  SOURCES neigh/free_space.cpp neigh/knn_index.cpp neigh/neighborhoods.cpp neigh/normals.cpp
          neigh/scan_stats.cpp
  PUBLIC_DEPS c2c::core
  PRIVATE_DEPS TBB::tbb nanoflann::nanoflann)
target_sources(c2c_neigh PRIVATE neigh/grid_mesh.cpp)

set(C2C_OCCT_LIBS TKernel TKMath TKG3d TKGeomBase TKBRep TKTopAlgo TKPrim TKBO TKBool TKMesh
    TKShHealing TKXSBase TKSTEP TKIGES TKSTL TKGeomAlgo TKFillet TKOffset TKLCAF TKCAF TKXCAF TKXDESTEP)

c2c_module(brep
  SOURCES brep/shape.cpp brep/faceted.cpp brep/face_analysis.cpp brep/patches.cpp
          brep/occt_geometry.cpp brep/arrangement.cpp brep/merge_pieces.cpp brep/solid.cpp brep/closure.cpp
          brep/tessellation.cpp brep/guarded_occt.cpp
  PUBLIC_DEPS c2c::core c2c::fit
  PRIVATE_DEPS ${C2C_OCCT_LIBS})
# OpenCASCADE stays inside the modules that use it: its headers and the inside of c2c::Shape
# (src/brep/occt_shape.h) are private to brep, export and synth.
function(c2c_uses_occt target)
  target_include_directories(${target} SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/brep)
endfunction()
c2c_uses_occt(c2c_brep)

c2c_module(export
  SOURCES export/write_shape.cpp
  PUBLIC_DEPS c2c::brep
  PRIVATE_DEPS c2c::io ${C2C_OCCT_LIBS})
c2c_uses_occt(c2c_export)

c2c_module(fit
  SOURCES fit/surface.cpp fit/fit_result.cpp fit/geometric_fit.cpp fit/quadric.cpp
          fit/fit_primitives.cpp fit/select_surface.cpp fit/surface_json.cpp fit/bspline.cpp
  PUBLIC_DEPS c2c::core
  PRIVATE_DEPS TBB::tbb)

c2c_module(synth
  SOURCES synth/sample_surface.cpp synth/model_library.cpp synth/free_form_models.cpp synth/complex_models.cpp
          synth/sample_model.cpp
          synth/virtual_scanner.cpp synth/sensor_model.cpp synth/model_truth.cpp
          synth/truth_files.cpp synth/scene_model.cpp
  PUBLIC_DEPS c2c::fit c2c::brep
  PRIVATE_DEPS c2c::export c2c::io ${C2C_OCCT_LIBS})
c2c_uses_occt(c2c_synth)

c2c_module(eval
  SOURCES eval/param_error.cpp eval/assignment.cpp eval/segmentation_metrics.cpp
          eval/scene_metrics.cpp
          eval/surface_distance.cpp eval/solid_metrics.cpp
  PUBLIC_DEPS c2c::fit c2c::brep
  PRIVATE_DEPS c2c::neigh c2c::synth)

include(${PROJECT_SOURCE_DIR}/cmake/report_viewer.cmake)
c2c_module(report
  SOURCES report/conversion_report.cpp report/scan_hints.cpp
          report/html_report.cpp ${C2C_REPORT_TEMPLATE_SOURCE}
  PUBLIC_DEPS c2c::fit c2c::brep nlohmann_json::nlohmann_json)
target_include_directories(c2c_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/report)

c2c_module(segment
  SOURCES segment/segmentation.cpp segment/segmenter.cpp segment/growth.cpp segment/merges.cpp segment/free_form.cpp
          segment/boundaries.cpp segment/tangent_cut.cpp segment/kinds.cpp segment/double_walls.cpp
          segment/scene.cpp
  PUBLIC_DEPS c2c::fit c2c::neigh
  PRIVATE_DEPS TBB::tbb)

c2c_module(snap
  SOURCES snap/snap.cpp snap/problem.cpp snap/relations.cpp
  PUBLIC_DEPS c2c::fit)

c2c_module(retrieve
  SOURCES retrieve/features.cpp retrieve/model_index.cpp retrieve/search.cpp
          retrieve/hypotheses.cpp retrieve/verify.cpp
  PUBLIC_DEPS c2c::fit c2c::brep
  PRIVATE_DEPS c2c::neigh c2c::io nlohmann_json::nlohmann_json)

c2c_module(pipeline
  SOURCES pipeline/convert.cpp pipeline/outputs.cpp pipeline/fit_points.cpp
  PUBLIC_DEPS c2c::segment c2c::snap c2c::brep c2c::report c2c::io c2c::retrieve
  PRIVATE_DEPS c2c::neigh c2c::export)
