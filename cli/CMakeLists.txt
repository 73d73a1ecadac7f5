add_executable(vantage src/main.cpp)
target_link_libraries(vantage PRIVATE vantage::geometry CLI11::CLI11)
vantage_set_warnings(vantage)
install(TARGETS vantage RUNTIME DESTINATION bin)
