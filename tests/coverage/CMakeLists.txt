vantage_test(coverage_tests
  SOURCES
    bitset_test.cpp
    engine_test.cpp
    face_test.cpp
    fov_test.cpp
    ray_caster_test.cpp
    report_test.cpp
    roi_test.cpp
    roi_from_room_test.cpp
    tiled_visibility_test.cpp
    volume_test.cpp
  LIBS vantage::coverage ${OCTOMAP_LIBRARIES})
# roi_test builds a tiny OctoMap file.
target_include_directories(coverage_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# roi_from_room_test reads the private roi_from_room.hpp.
target_include_directories(coverage_tests PRIVATE ${PROJECT_SOURCE_DIR}/coverage/src)
