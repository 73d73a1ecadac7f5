# Tests of planning/: one <file>_test.cpp per planning/src/<file>.cpp. Some
# check their layouts with report::EvaluateLayout, the reference coverage check.
vantage_test(planning_tests
  SOURCES
    objectives_test.cpp
    paper_pso_test.cpp
    refine_test.cpp
    refine_surrogate_test.cpp
  LIBS vantage::planning vantage::report nlohmann_json::nlohmann_json TBB::tbb)
# refine_surrogate_test reaches the surrogate's private header (planning/src).
target_include_directories(planning_tests PRIVATE ${PROJECT_SOURCE_DIR}/planning/src)
# Set-cover planner tests (candidates, set cover, relaxed bound, planner).
vantage_test(planning_setcover_tests
  SOURCES
    candidates_test.cpp
    relaxed_bound_test.cpp
    set_cover_test.cpp
    set_cover_planner_test.cpp
  LIBS vantage::planning vantage::report)
# The sparse, large-scale set cover (sparse_cover.hpp and its solvers).
vantage_test(planning_sparse_tests
  SOURCES
    colgen_bound_test.cpp
    continuous_bound_test.cpp
    cover_bound_test.cpp
    reduce_test.cpp
    rwls_test.cpp
    scale_planner_test.cpp
    sparse_cover_test.cpp
    sparse_ilp_test.cpp
  LIBS vantage::planning PkgConfig::CBC TBB::tbb)
