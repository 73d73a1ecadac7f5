# The layout module: layout data and files, evaluation reports and heat maps.
# Optimisers add their sources to this list.
vantage_module(layout SOURCES
  src/asbuilt_io.cpp
  src/atomic_file.cpp
  src/coverage_map.cpp
  src/evaluate.cpp
  src/export_csv.cpp
  src/export_plan.cpp
  src/json_lines.cpp
  src/layout.cpp
  src/layout_io.cpp
  src/objectives.cpp
  src/paper_pso.cpp
  src/refine.cpp
  src/verify.cpp
  # Set-cover planner (candidate grid, exact ILP, continuous lower bound).
  src/candidates.cpp
  src/planner.cpp
  src/relaxed_bound.cpp
  src/set_cover.cpp
  src/set_cover_planner.cpp
)
target_link_libraries(vantage_layout
  PUBLIC vantage::coverage vantage::geometry
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO)
# As-built files (src/asbuilt_io.cpp) are YAML (or JSON read as YAML).
target_link_libraries(vantage_layout PRIVATE yaml-cpp)
# The paper's PSO (pagmo2), continuous refinement (NLopt), parallel swarms (TBB).
target_link_libraries(vantage_layout PRIVATE Pagmo::pagmo NLopt::nlopt TBB::tbb)
# The set-cover ILP (src/set_cover.cpp): COIN-OR CBC.
target_link_libraries(vantage_layout PRIVATE PkgConfig::CBC)
