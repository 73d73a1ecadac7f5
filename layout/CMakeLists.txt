# Not built yet: an interface target keeps the layering visible.
add_library(vantage_layout INTERFACE)
add_library(vantage::layout ALIAS vantage_layout)
