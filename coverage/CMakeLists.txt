vantage_module(coverage SOURCES
  src/bitset.cpp
  src/engine.cpp
  src/face.cpp
  src/fov.cpp
  src/ray_caster.cpp
  src/tiled_visibility.cpp
  src/volume.cpp
  src/report.cpp
  src/roi.cpp
  src/roi_from_room.cpp
)
target_link_libraries(vantage_coverage
  PUBLIC vantage::geometry
  PRIVATE embree TBB::tbb ${OCTOMAP_LIBRARIES})
target_include_directories(vantage_coverage SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# The FOV kernels: no FMA contraction, so the scalar reference and every SIMD
# path evaluate the same float operations and agree bit for bit (fov.hpp).
set_source_files_properties(src/fov.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
