# The Python module `cloud2cad` (pybind11): the system Python 3 (Debian's python3, the one
# FreeCAD embeds), numpy arrays in and out. Importable from build/release/python after the build;
# `cmake --install` puts it into the prefix's dist-packages.
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(cloud2cad_python MODULE module.cpp arrays.cpp conversion.cpp)
set_target_properties(cloud2cad_python PROPERTIES OUTPUT_NAME cloud2cad
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(cloud2cad_python PRIVATE c2c::io c2c::pipeline c2c::retrieve c2c::export
                      nlohmann_json::nlohmann_json TBB::tbb)
c2c_warnings(cloud2cad_python)

set(C2C_PYTHON_INSTALL_DIR
    "lib/python3.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python module (relative to the prefix)")
install(TARGETS cloud2cad_python LIBRARY DESTINATION ${C2C_PYTHON_INSTALL_DIR})
install(FILES freecad/ImportScanAsSolid.FCMacro DESTINATION ${CMAKE_INSTALL_DATADIR}/cloud2cad)

if(C2C_BUILD_TESTS)
  # pytest on the built module, with the CLI beside it for the same-result checks.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    LABELS integration TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};C2C_CLI=$<TARGET_FILE:cloud2cad>;C2C_SOURCE_DIR=${PROJECT_SOURCE_DIR};C2C_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data")
endif()
