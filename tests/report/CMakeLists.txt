# Tests of report/: one <file>_test.cpp per report/src/<file>.cpp (export_test
# covers export_csv.cpp and export_plan.cpp).
vantage_test(report_tests
  SOURCES
    coverage_map_test.cpp
    evaluate_test.cpp
    export_test.cpp
    html_export_test.cpp
    verify_test.cpp
  LIBS vantage::report PkgConfig::CAIRO nlohmann_json::nlohmann_json)
