# libFuzzer targets (the debug preset: clang with ASan and UBSan): one per scan reader
# (read_fuzz.cpp), per JSON loader (json_fuzz.cpp: report.json, SCAN.gt.json, the model index) and
# per CAD format `index` reads (cad_fuzz.cpp: STEP, IGES). Each has two CTest tests from its seed
# corpus in corpus/<name>: `fuzz.<name>` runs a fixed number of inputs from a fixed seed (label
# fuzz, in CI: the same inputs on every machine, so a green run here is green there) and
# `fuzz-long.<name>` 10 minutes from a random seed (label fuzz-long). New inputs go to the build
# folder; a finding is written there as crash-<name>-*, to be added to corpus/<name> once fixed.
# The fixed-seed run is the same everywhere for the same clang and corpus: libFuzzer reads the seed
# files in directory order, shuffles them and sorts them by size, so two corpus files of one size
# would make their order depend on the directory (keep their sizes apart).

# c2c_fuzz(NAME SOURCE RUNS DEFINITIONS LIBS): RUNS inputs in CI, each target's share of a few
# minutes: the scan readers run about 20,000 inputs a second, the JSON loaders 2,000 to 17,000, the
# CAD readers 7 to 10 (STEP) and 9 to 13 (IGES), for read_cad forks a sanitized process for each
# file.
add_custom_target(fuzz_targets)  # every target below (the fuzz build preset)

# One run of fuzz_NAME as the CTest test LABEL.NAME: SEED, LENGTH and MEMORY are libFuzzer's flags.
function(c2c_fuzz_run name label seed length memory timeout)
  set(grown ${CMAKE_CURRENT_BINARY_DIR}/corpus-${label}-${name})  # emptied before each run
  add_test(NAME ${label}.${name}
           COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && shift && exec \"$@\"" fuzz ${grown}
                   $<TARGET_FILE:fuzz_${name}> ${seed} ${length} -timeout=10 ${memory}
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}- -print_final_stats=1
                   ${grown} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${label}.${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout})
endfunction()

# FORKS: the target forks (read_cad's guarded child). Then libFuzzer runs no RSS-watching thread
# and limits single allocations instead: clang 14's ASan takes no lock around fork, so a fork
# while that thread holds an allocator lock (it does as it starts, next to the first input) leaves
# the child waiting on it for ever, and the input reads as a hang.
function(c2c_fuzz name source runs)
  cmake_parse_arguments(F "FORKS" "" "DEFINITIONS;LIBS" ${ARGN})
  set(memory -rss_limit_mb=2048)
  if(F_FORKS)
    set(memory -rss_limit_mb=0 -malloc_limit_mb=2048)
  endif()
  add_executable(fuzz_${name} ${source})
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINITIONS})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets fuzz_${name})
  c2c_fuzz_run(${name} fuzz -seed=1 -runs=${runs} "${memory}" 600)
  c2c_fuzz_run(${name} fuzz-long -seed=0 -max_total_time=600 "${memory}" 900)
endfunction()

foreach(format ply pcd las xyz off obj stl)
  set(file "fuzz.${format}")
  if(format STREQUAL "xyz")
    set(file "fuzz.pts")  # the PTS conventions (a count line, intensity before colour) too
  endif()
  c2c_fuzz(${format} read_fuzz.cpp 1000000
           DEFINITIONS C2C_FUZZ_PARSE=parse_${format} C2C_FUZZ_FILE="${file}" LIBS c2c::io)
endforeach()
c2c_fuzz(report json_fuzz.cpp 200000 DEFINITIONS C2C_FUZZ_JSON=1 LIBS c2c::report)
c2c_fuzz(truth json_fuzz.cpp 200000 DEFINITIONS C2C_FUZZ_JSON=2 LIBS c2c::synth)
c2c_fuzz(index json_fuzz.cpp 50000 DEFINITIONS C2C_FUZZ_JSON=3 LIBS c2c::retrieve)
# STEP's 300 inputs take about 30 s, IGES's 1,000 about 50 s.
c2c_fuzz(step cad_fuzz.cpp 300 FORKS DEFINITIONS C2C_FUZZ_EXT=".step" LIBS c2c::brep)
c2c_fuzz(iges cad_fuzz.cpp 1000 FORKS DEFINITIONS C2C_FUZZ_EXT=".iges" LIBS c2c::brep)
