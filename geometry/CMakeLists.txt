vantage_module(geometry SOURCES
  src/camera_model.cpp
  src/error.cpp
  src/mesh_io.cpp
  src/pinhole.cpp
  src/pose.cpp
  src/rail.cpp
  src/room.cpp
  src/scene.cpp
  src/scene_io.cpp
  src/units.cpp
)
target_link_libraries(vantage_geometry PUBLIC Eigen3::Eigen)
# CGAL (mesh I/O, polygon checks; only src/mesh_io.cpp includes it) and yaml-cpp
# (scene files) are implementation details.
target_link_libraries(vantage_geometry PRIVATE CGAL::CGAL yaml-cpp)
