# The `vantage` executable: one source file per verb (src/verb_<name>.cpp).
add_executable(vantage
  src/main.cpp
  src/verb_validate.cpp
)
target_link_libraries(vantage PRIVATE vantage::coverage vantage::geometry CLI11::CLI11)
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}")
vantage_set_warnings(vantage)
install(TARGETS vantage RUNTIME DESTINATION bin)
