# The HTML report's viewer: web/src bundled with three.js (npm, web/package-lock.json) by
# esbuild, inlined into web/src/report.html, and compiled into c2c::report as one string.
# Sets C2C_REPORT_TEMPLATE_SOURCE to the generated C++ file.
set(C2C_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(C2C_ESBUILD ${C2C_WEB_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${C2C_ESBUILD} OR NOT EXISTS ${C2C_WEB_DIR}/node_modules/three/package.json)
  message(FATAL_ERROR "The HTML report viewer needs its npm packages in web/node_modules: "
                      "run ./scripts/setup (it runs 'npm ci' in web/).")
endif()
file(GLOB C2C_VIEWER_SOURCES CONFIGURE_DEPENDS ${C2C_WEB_DIR}/src/*.js)
set(C2C_VIEWER_BUNDLE ${CMAKE_BINARY_DIR}/web/viewer.js)
set(C2C_REPORT_TEMPLATE_SOURCE ${CMAKE_BINARY_DIR}/generated/report_template.cpp)
add_custom_command(
  OUTPUT ${C2C_VIEWER_BUNDLE}
  COMMAND ${C2C_ESBUILD} ${C2C_WEB_DIR}/src/viewer.js --bundle --minify --format=iife
          --target=es2020 --charset=ascii --legal-comments=inline --log-level=warning
          --outfile=${C2C_VIEWER_BUNDLE}
  DEPENDS ${C2C_VIEWER_SOURCES} ${C2C_WEB_DIR}/package-lock.json
  COMMENT "Bundling the report viewer (three.js) with esbuild"
  VERBATIM)
add_custom_command(
  OUTPUT ${C2C_REPORT_TEMPLATE_SOURCE}
  COMMAND ${CMAKE_COMMAND} -DPAGE=${C2C_WEB_DIR}/src/report.html -DSCRIPT=${C2C_VIEWER_BUNDLE}
          -DOUT=${C2C_REPORT_TEMPLATE_SOURCE} -P ${PROJECT_SOURCE_DIR}/cmake/embed_report_template.cmake
  DEPENDS ${C2C_VIEWER_BUNDLE} ${C2C_WEB_DIR}/src/report.html ${PROJECT_SOURCE_DIR}/cmake/embed_report_template.cmake
  COMMENT "Embedding the report page"
  VERBATIM)
