# c2c_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Declares the library target c2c_<NAME> with alias c2c::<NAME>, the project's include directory,
# and warnings.
function(c2c_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(c2c_${name} ${M_SOURCES})
  add_library(c2c::${name} ALIAS c2c_${name})
  target_include_directories(c2c_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(c2c_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  c2c_warnings(c2c_${name})
endfunction()

function(c2c_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()
