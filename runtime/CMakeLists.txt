# Not built yet: an interface target keeps the layering visible.
add_library(vantage_runtime INTERFACE)
add_library(vantage::runtime ALIAS vantage_runtime)
