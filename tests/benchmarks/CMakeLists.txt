# Google Benchmark targets (run by scripts/bench.sh). One executable per module.
function(vantage_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  vantage_set_warnings(${name})
endfunction()

vantage_bench(vantage_bench_coverage SOURCES coverage_bench.cpp LIBS vantage::coverage)
vantage_bench(vantage_bench_planning SOURCES paper_pso_bench.cpp LIBS vantage::planning)
target_compile_definitions(vantage_bench_planning PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vantage_bench(vantage_bench_runtime SOURCES runtime_bench.cpp LIBS vantage::runtime)
vantage_bench(vantage_bench_followme SOURCES followme_bench.cpp LIBS vantage::runtime)
target_include_directories(vantage_bench_followme PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# Stand-alone benchmarks with their own main() (print tables; no Google Benchmark).
function(vantage_bench_main name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vantage::planning)
  vantage_set_warnings(${name})
endfunction()

vantage_bench_main(vantage_bench_set_cover set_cover_bench.cpp)
vantage_bench_main(vantage_bench_cover_bound cover_bound_bench.cpp)
vantage_bench_main(vantage_bench_colgen colgen_bound_bench.cpp)
# CBC with its cuts on a dumped restricted problem: the LP bound against the optimum.
vantage_bench_main(vantage_bench_cover_exact cover_exact_bench.cpp)
target_link_libraries(vantage_bench_cover_exact PRIVATE PkgConfig::CBC)
# Self-calibration solver cost per LM iteration (5 and 50 cameras).
vantage_bench(vantage_bench_calibration SOURCES calibration_bench.cpp
              LIBS vantage::calibration)

# MPC solve time per control tick (median, p99; issue 18's 10 ms budget).
vantage_bench(vantage_bench_mpc SOURCES mpc_bench.cpp LIBS vantage::runtime_mpc)
