vantage_test(geometry_tests
  SOURCES
    camera_model_test.cpp
    pinhole_test.cpp
    pose_test.cpp
    rail_test.cpp
    room_test.cpp
  LIBS vantage::geometry)
