include(CMakePackageConfigHelpers)
install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION lib/cmake/vantage)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake.in [=[
@PACKAGE_INIT@
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 NO_MODULE)
find_dependency(embree 3)
find_dependency(CGAL)
find_dependency(octomap)
find_dependency(yaml-cpp)
find_dependency(nlohmann_json)
find_dependency(TBB)
find_dependency(pagmo)
find_dependency(NLopt)
find_dependency(PkgConfig)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
include("${CMAKE_CURRENT_LIST_DIR}/vantageTargets.cmake")
]=])
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
    INSTALL_DESTINATION lib/cmake/vantage)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
        DESTINATION lib/cmake/vantage)
