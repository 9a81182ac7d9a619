# Before any target: the install interface below names CMAKE_INSTALL_INCLUDEDIR.
include(GNUInstallDirs)

# Every kernel adds its launcher as src/<kernel>.cpp; the glob keeps this list from being a merge point.
file(GLOB PARVIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cpu/*.cpp)
add_library(parvis ${PARVIS_SOURCES})
add_library(parvis::parvis ALIAS parvis)

if(PARVIS_WITH_OPENCL)
  include(${PROJECT_SOURCE_DIR}/kernels/kernels.cmake)
  target_sources(parvis PRIVATE
    opencl/cl_status.cpp
    opencl/device_selection.cpp
    opencl/embedded_kernels.cpp
    opencl/fault_injection.cpp
    opencl/opencl_backend.cpp
    ${PARVIS_EMBEDDED_KERNELS_CPP})
  target_compile_definitions(parvis PRIVATE PARVIS_WITH_OPENCL)
  target_link_libraries(parvis PRIVATE OpenCL::OpenCL)
endif()

target_compile_features(parvis PUBLIC cxx_std_17)
set_target_properties(parvis PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON
                                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(parvis
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(parvis
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads
  PRIVATE TBB::tbb parvis_warnings)
target_include_directories(parvis SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Most sources reach Eigen and OpenCV through the public headers: parse them once per build. Only
# parvis's own build uses this; a consumer's sources compile without it (tests/downstream checks).
target_precompile_headers(parvis PRIVATE <Eigen/Geometry> <opencv2/core.hpp> <algorithm> <cmath> <memory>
                          <string> <vector>)

# The SPEC's float formulas are reproducible only when evaluated as written: the CPU bodies live in
# public headers, so every consumer compiles them without contraction into fused multiply-adds.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(parvis PUBLIC -ffp-contract=off)
endif()

if(PARVIS_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS parvis EXPORT parvisTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS parvis_warnings EXPORT parvisTargets)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/parvis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT parvisTargets NAMESPACE parvis:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parvis)
  configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/parvis-config.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/parvis-config.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parvis)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/parvis-config-version.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/parvis-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/parvis-config-version.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parvis)
endif()
