# The drawing kit of the report and the runtime's plots (cairo): an in-memory
# SVG/PDF/PNG surface with RAII and the primitives every drawing repeats. Only
# the drawing modules link it; the runtime itself links no drawing library.
vantage_module(canvas SOURCES src/canvas.cpp)
target_link_libraries(vantage_canvas PUBLIC PkgConfig::CAIRO Eigen3::Eigen)
