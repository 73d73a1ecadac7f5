# The planning module: objectives and the optimisers that turn a scene into a
# layout (the paper's PSO, continuous refinement, the set-cover planner).
vantage_module(planning SOURCES
  src/objectives.cpp
  src/paper_pso.cpp
  src/planner.cpp
  src/refine.cpp
  src/refine_surrogate.cpp
  # Set-cover planner (candidate grid, exact ILP, continuous lower bound).
  src/candidates.cpp
  src/relaxed_bound.cpp
  src/set_cover.cpp
  src/set_cover_planner.cpp
  # Sparse, large-scale set cover: the problem type, reductions, row-weighting
  # local search, LP/Lagrangian bounds, the exact ILP, row generation.
  src/colgen_bound.cpp
  src/continuous_bound.cpp
  src/cover_bound.cpp
  src/reduce.cpp
  src/rwls.cpp
  src/scale_planner.cpp
  src/sparse_cover.cpp
  src/sparse_ilp.cpp
)
target_link_libraries(vantage_planning
  PUBLIC vantage::layout vantage::coverage vantage::geometry
  PRIVATE nlohmann_json::nlohmann_json)
# The paper's PSO (pagmo2), continuous refinement (NLopt), parallel swarms (TBB).
target_link_libraries(vantage_planning PRIVATE Pagmo::pagmo NLopt::nlopt TBB::tbb)
# The set-cover ILP (src/set_cover.cpp): COIN-OR CBC.
target_link_libraries(vantage_planning PRIVATE PkgConfig::CBC)
