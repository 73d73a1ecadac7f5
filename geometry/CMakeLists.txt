vantage_module(geometry SOURCES
  src/camera_model.cpp
  src/errors.cpp
  src/format.cpp
  src/limits.cpp
  src/mesh_decimate.cpp
  src/mesh_io.cpp
  src/pinhole.cpp
  src/points_io.cpp
  src/pose.cpp
  src/rail.cpp
  src/room.cpp
  src/scene.cpp
  src/scene_io.cpp
  src/shell.cpp
  src/surface.cpp
  src/units.cpp
  src/yaml_reader.cpp
)
# yaml-cpp is public: the detail header vantage/geometry/detail/yaml_reader.hpp
# (the YAML reader shared with layout's as-built files) exposes YAML::Node.
target_link_libraries(vantage_geometry PUBLIC Eigen3::Eigen yaml-cpp)
# CGAL (mesh I/O, polygon checks, decimation; only src/mesh_io.cpp and
# src/mesh_decimate.cpp include it) is an
# implementation detail.
target_link_libraries(vantage_geometry PRIVATE CGAL::CGAL)
