# The report module: coverage evaluation and heat maps, installer exports (CSV,
# SVG plan, PDF mounting sheets, HTML 3-D view) and the as-built verification.
vantage_module(report SOURCES
  src/coverage_map.cpp
  src/evaluate.cpp
  src/export_csv.cpp
  src/export_plan.cpp
  src/html_export.cpp
  src/verify.cpp
)
target_link_libraries(vantage_report
  PUBLIC vantage::layout vantage::coverage vantage::geometry
  PRIVATE vantage::canvas nlohmann_json::nlohmann_json PkgConfig::CAIRO)

# The HTML view inlines three.js from Debian's libjs-three (r111: the UMD build
# and its OrbitControls) and its own script, embedded into the library at
# configure time (cmake/EmbedText.cmake): the page needs no network or file.
# Without libjs-three the html format is reported as unavailable (exit 2).
option(VANTAGE_HTML_VIEW "export --format html (needs libjs-three)" ON)
find_file(VANTAGE_THREE_JS three.min.js
          PATHS /usr/share/javascript/three PATH_SUFFIXES build NO_DEFAULT_PATH
          DOC "three.js UMD build (Debian libjs-three)")
find_file(VANTAGE_THREE_ORBIT_JS OrbitControls.js
          PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH
          DOC "three.js OrbitControls, UMD (Debian libjs-three)")
if(VANTAGE_HTML_VIEW AND VANTAGE_THREE_JS AND VANTAGE_THREE_ORBIT_JS)
  include(cmake/EmbedText.cmake)
  set(_assets ${CMAKE_CURRENT_BINARY_DIR}/html_assets)
  vantage_embed_text(${_assets}/three_js.cpp ThreeJsSource
                     ${VANTAGE_THREE_JS} ${VANTAGE_THREE_ORBIT_JS})
  vantage_embed_text(${_assets}/viewer_js.cpp ViewerJsSource
                     ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.js)
  vantage_embed_text(${_assets}/viewer_css.cpp ViewerCssSource
                     ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.css)
  target_sources(vantage_report PRIVATE
                 ${_assets}/three_js.cpp ${_assets}/viewer_js.cpp ${_assets}/viewer_css.cpp)
  target_compile_definitions(vantage_report PRIVATE VANTAGE_HAVE_THREE_JS=1)
  message(STATUS "vantage export --format html: three.js from ${VANTAGE_THREE_JS}")
elseif(VANTAGE_HTML_VIEW)
  message(WARNING "libjs-three not found (/usr/share/javascript/three): "
                  "`vantage export --format html` is disabled; install libjs-three "
                  "and reconfigure")
else()
  message(STATUS "vantage export --format html: off (VANTAGE_HTML_VIEW)")
endif()
