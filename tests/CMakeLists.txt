include(GoogleTest)

# `unit_tests` builds every test of the unit label (what the debug preset builds and runs).
add_custom_target(unit_tests)

# c2c_test(NAME SOURCES ... LIBS ... [LABEL unit|integration])
function(c2c_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    C2C_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data"
    C2C_CLI="$<TARGET_FILE:cloud2cad>"
    C2C_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  c2c_warnings(${name})
  # Every test has a time limit: a hang fails, it never stalls the suite.
  set(timeout_unit 300)
  set(timeout_integration 900)
  if(NOT DEFINED timeout_${T_LABEL})
    message(FATAL_ERROR "c2c_test(${name}): unknown LABEL ${T_LABEL} (unit or integration)")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${timeout_${T_LABEL}} DISCOVERY_TIMEOUT 60)
  if(T_LABEL STREQUAL "unit")
    add_dependencies(unit_tests ${name})
  endif()
endfunction()

c2c_test(core_test
  SOURCES core/base64_test.cpp core/point_cloud_test.cpp core/palette_test.cpp
          core/deadline_test.cpp
  LIBS c2c::core)
c2c_test(io_test
  SOURCES io/ply_test.cpp io/xyz_test.cpp io/pcd_test.cpp io/las_test.cpp io/mesh_formats_test.cpp
          io/read_scan_test.cpp io/malformed_input_test.cpp io/real_scans_test.cpp io/labels_file_test.cpp
          io/length_unit_test.cpp
  LIBS c2c::io c2c::neigh liblzf::liblzf)
c2c_test(neigh_test
  SOURCES neigh/knn_test.cpp neigh/normals_test.cpp neigh/scan_stats_test.cpp
          neigh/grid_test.cpp neigh/coarsen_test.cpp
  LIBS c2c::neigh c2c::io)
c2c_test(brep_test
  SOURCES brep/faceted_test.cpp brep/solid_test.cpp brep/tessellation_test.cpp brep/read_cad_test.cpp
          brep/guarded_occt_test.cpp brep/face_analysis_test.cpp brep/occt_geometry_test.cpp
          brep/arrangement_test.cpp
  LIBS c2c::brep c2c::export c2c::neigh c2c::synth)
# The guard of OCCT's calls and the arrangement are private to brep: their tests reach in.
target_include_directories(brep_test SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_include_directories(brep_test PRIVATE ${PROJECT_SOURCE_DIR}/src/brep)
c2c_test(export_test
  SOURCES export/write_shape_test.cpp
  LIBS c2c::export c2c::brep)
c2c_test(cli_test
  SOURCES cli/cli_test.cpp cli/report_cli_test.cpp cli/retrieve_cli_test.cpp cli/real_scans_cli_test.cpp
  LIBS c2c::brep c2c::io c2c::synth nlohmann_json::nlohmann_json
  LABEL integration)
add_dependencies(cli_test cloud2cad)
target_compile_definitions(cli_test PRIVATE C2C_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/test-artifacts")
c2c_test(fit_test
  SOURCES fit/surface_test.cpp fit/geometric_fit_test.cpp fit/quadric_test.cpp fit/select_test.cpp
          fit/bspline_test.cpp
  LIBS c2c::fit c2c::neigh c2c::synth c2c::eval)
c2c_test(synth_test
  SOURCES synth/sample_model_test.cpp synth/virtual_scanner_test.cpp synth/truth_files_test.cpp
  LIBS c2c::synth c2c::brep c2c::export)
c2c_test(eval_test
  SOURCES eval/eval_test.cpp
  LIBS c2c::eval)
c2c_test(segment_test
  SOURCES segment/segmentation_test.cpp
  LIBS c2c::segment c2c::synth c2c::eval)
c2c_test(snap_test
  SOURCES snap/snap_test.cpp
  LIBS c2c::snap c2c::synth)
c2c_test(pipeline_test
  SOURCES pipeline/convert_test.cpp pipeline/outputs_test.cpp pipeline/scene_test.cpp
  LIBS c2c::pipeline c2c::synth c2c::eval c2c::export)
c2c_test(real_scenes_test
  SOURCES pipeline/real_scenes_test.cpp
  LIBS c2c::pipeline c2c::io c2c::eval c2c::export
  LABEL integration)
c2c_test(report_test
  SOURCES report/scan_hints_test.cpp report/html_report_test.cpp report/conversion_report_test.cpp
  LIBS c2c::report)
c2c_test(retrieve_test
  SOURCES retrieve/retrieve_test.cpp
  LIBS c2c::retrieve c2c::pipeline c2c::synth c2c::export c2c::neigh)

# The house rules of ARCHITECTURE.md that a script checks (tests/rules/house_rules.sh), as unit
# tests: CI keeps them.
find_program(C2C_CLANG_FORMAT NAMES clang-format-14 clang-format)
find_program(C2C_CTAGS NAMES ctags-universal universal-ctags ctags)
set(rule_tool_format ${C2C_CLANG_FORMAT})
set(rule_tool_function-length ${C2C_CTAGS})
foreach(rule format file-length function-length occt-includes)
  add_test(NAME rules.${rule}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rules/house_rules.sh ${rule} ${PROJECT_SOURCE_DIR}
                   ${rule_tool_${rule}})
  set_tests_properties(rules.${rule} PROPERTIES LABELS unit TIMEOUT 300)
endforeach()
