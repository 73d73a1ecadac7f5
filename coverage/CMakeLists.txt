# Not built yet: an interface target keeps the layering visible.
add_library(vantage_coverage INTERFACE)
add_library(vantage::coverage ALIAS vantage_coverage)
