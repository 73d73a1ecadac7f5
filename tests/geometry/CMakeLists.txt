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
    yaml_reader_test.cpp
  LIBS vantage::geometry)
