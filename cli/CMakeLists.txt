# The `vantage` executable: one source file per verb (src/verb_<name>.cpp).
add_executable(vantage
  src/main.cpp
  src/verb_validate.cpp
)
target_link_libraries(vantage PRIVATE vantage::coverage vantage::geometry CLI11::CLI11)
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}")
vantage_set_warnings(vantage)
install(TARGETS vantage RUNTIME DESTINATION bin)
if(VANTAGE_EXPERIMENTAL)
  # check, export, verify, plan (with its progress line and Ctrl-C handling), simulate.
  target_sources(vantage PRIVATE src/verb_check.cpp src/verb_export.cpp src/verb_verify.cpp
                                 src/verb_plan.cpp src/progress.cpp src/signals.cpp
                                 src/verb_simulate.cpp)
  target_link_libraries(vantage PRIVATE vantage::layout vantage::runtime)
  target_compile_definitions(vantage PRIVATE VANTAGE_EXPERIMENTAL=1)
endif()
