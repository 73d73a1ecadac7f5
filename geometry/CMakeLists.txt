vantage_module(geometry SOURCES
  src/camera_model.cpp
  src/error.cpp
  src/pinhole.cpp
  src/pose.cpp
  src/rail.cpp
  src/room.cpp
  src/scene.cpp
  src/units.cpp
)
target_link_libraries(vantage_geometry PUBLIC Eigen3::Eigen)
