# The report module: coverage evaluation and heat maps, installer exports (CSV,
# SVG plan, PDF mounting sheets) and the as-built verification.
vantage_module(report SOURCES
  src/coverage_map.cpp
  src/evaluate.cpp
  src/export_csv.cpp
  src/export_plan.cpp
  src/verify.cpp
)
target_link_libraries(vantage_report
  PUBLIC vantage::layout vantage::coverage vantage::geometry
  PRIVATE vantage::canvas nlohmann_json::nlohmann_json PkgConfig::CAIRO)
