vantage_test(geometry_tests
  SOURCES
    camera_model_test.cpp
    mesh_decimate_test.cpp
    mesh_io_test.cpp
    pinhole_test.cpp
    pose_test.cpp
    rail_test.cpp
    room_test.cpp
    scene_io_test.cpp
    scene_io_room_test.cpp
    shell_test.cpp
    points_io_test.cpp
    surface_test.cpp
    yaml_reader_test.cpp
  LIBS vantage::geometry)
# points_io_test reads the private points_io.hpp.
target_include_directories(geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/geometry/src)
