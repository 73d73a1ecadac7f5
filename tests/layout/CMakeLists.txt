# Tests of layout/: one <file>_test.cpp per layout/src/<file>.cpp.
vantage_test(layout_tests
  SOURCES
    coverage_map_test.cpp
    evaluate_test.cpp
    layout_io_test.cpp
    layout_test.cpp
    objectives_test.cpp
    paper_pso_test.cpp
    refine_test.cpp
  LIBS vantage::layout PkgConfig::CAIRO nlohmann_json::nlohmann_json)
# Set-cover planner tests (candidates, set cover, relaxed bound, planner).
vantage_test(layout_setcover_tests
  SOURCES
    candidates_test.cpp
    relaxed_bound_test.cpp
    set_cover_test.cpp
    set_cover_planner_test.cpp
  LIBS vantage::layout)
# Installer exports and as-built verification.
vantage_test(layout_installer_tests
  SOURCES
    asbuilt_io_test.cpp
    export_test.cpp
    verify_test.cpp
  LIBS vantage::layout PkgConfig::CAIRO nlohmann_json::nlohmann_json)
