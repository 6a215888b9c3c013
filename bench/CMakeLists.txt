# Benchmarks: Google Benchmark programs; CGAL is the peer they measure against (benchmarks only).
find_package(CGAL QUIET)

add_executable(neigh_bench neigh_bench.cpp)
target_link_libraries(neigh_bench PRIVATE c2c::io c2c::neigh benchmark::benchmark TBB::tbb)
c2c_warnings(neigh_bench)
if(CGAL_FOUND)
  target_link_libraries(neigh_bench PRIVATE CGAL::CGAL)
  target_compile_definitions(neigh_bench PRIVATE C2C_BENCH_WITH_CGAL CGAL_LINKED_WITH_TBB)
  # CGAL's headers trip warnings we do not own.
  target_compile_options(neigh_bench PRIVATE -Wno-pedantic -Wno-deprecated-declarations)
else()
  message(STATUS "CGAL not found: benchmarks run without the peer column")
endif()

add_executable(fit_bench fit_bench.cpp)
target_link_libraries(fit_bench PRIVATE c2c::fit c2c::neigh c2c::synth c2c::eval)
c2c_warnings(fit_bench)

if(CGAL_FOUND)
  add_executable(segmentation_bench segmentation_bench.cpp)
  target_link_libraries(segmentation_bench PRIVATE c2c::synth c2c::eval c2c::pipeline
                        CGAL::CGAL TBB::tbb)
  target_compile_definitions(segmentation_bench PRIVATE CGAL_LINKED_WITH_TBB)
  target_compile_options(segmentation_bench PRIVATE -Wno-pedantic -Wno-deprecated-declarations)
  c2c_warnings(segmentation_bench)
endif()

add_executable(solid_bench solid_bench.cpp)
target_link_libraries(solid_bench PRIVATE c2c::pipeline c2c::synth c2c::eval)
c2c_warnings(solid_bench)

add_executable(scene_bench scene_bench.cpp)
target_link_libraries(scene_bench PRIVATE c2c::pipeline c2c::synth c2c::eval c2c::io)
target_compile_definitions(scene_bench PRIVATE C2C_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
c2c_warnings(scene_bench)

# Model search; the FPFH + RANSAC peer from Open3D (Debian's libopen3d-dev) when present.
find_package(Open3D QUIET)
add_executable(retrieve_bench retrieve_bench.cpp)
target_link_libraries(retrieve_bench PRIVATE c2c::retrieve c2c::pipeline c2c::synth c2c::export c2c::neigh)
c2c_warnings(retrieve_bench)
if(Open3D_FOUND)
  target_link_libraries(retrieve_bench PRIVATE Open3D::Open3D)
  target_compile_definitions(retrieve_bench PRIVATE C2C_BENCH_WITH_OPEN3D)
  target_compile_options(retrieve_bench PRIVATE -Wno-pedantic -Wno-deprecated-declarations)
else()
  message(STATUS "Open3D not found: retrieve_bench runs without the FPFH + RANSAC column")
endif()
