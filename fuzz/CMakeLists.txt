# libFuzzer targets, one per scan reader (the fuzz preset: clang with ASan and UBSan). Each has two
# CTest tests from the seed corpus in corpus/<format>: `fuzz.<format>` runs 1,000,000 inputs from a
# fixed seed (label fuzz, in CI: the same inputs on every machine, so a green run here is green
# there) and `fuzz-long.<format>` 10 minutes from a random seed (label fuzz-long). New inputs go to
# the build folder; a finding is written there as crash-<format>-*, to be added to
# corpus/<format> once fixed. The fixed-seed run is the same everywhere for the same clang and
# corpus: libFuzzer reads the seed files in directory order, shuffles them and sorts them by size,
# so two corpus files of one size would make their order depend on the directory (keep their sizes
# apart).
set(C2C_FUZZ_FORMATS ply pcd xyz off obj stl)
foreach(format ${C2C_FUZZ_FORMATS})
  add_executable(fuzz_${format} read_fuzz.cpp)
  set(file "fuzz.${format}")
  if(format STREQUAL "xyz")
    set(file "fuzz.pts")  # the PTS conventions (a count line, intensity before colour) too
  endif()
  target_compile_definitions(fuzz_${format} PRIVATE C2C_FUZZ_PARSE=parse_${format} C2C_FUZZ_FILE="${file}")
  target_link_libraries(fuzz_${format} PRIVATE c2c::io)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  foreach(run "fuzz;-seed=1;-runs=1000000;600" "fuzz-long;-seed=0;-max_total_time=600;900")
    list(GET run 0 label)
    list(GET run 1 seed)
    list(GET run 2 length)
    list(GET run 3 timeout)
    set(grown ${CMAKE_CURRENT_BINARY_DIR}/corpus-${label}-${format})  # emptied before each run
    add_test(NAME ${label}.${format}
             COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" fuzz ${grown}
                     $<TARGET_FILE:fuzz_${format}> ${seed} ${length} -timeout=10 -rss_limit_mb=2048
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${format}- -print_final_stats=1
                     ${grown} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${format})
    set_tests_properties(${label}.${format} PROPERTIES LABELS ${label} TIMEOUT ${timeout})
  endforeach()
endforeach()
