# The library, floor by floor (docs/architecture.md draws the include graph): sources are listed,
# not globbed, so that a stray file never becomes part of what robots link.
include(GNUInstallDirs)  # before any target: the install interface below names CMAKE_INSTALL_INCLUDEDIR

set(PARVIS_RUNTIME_SOURCES
  runtime/error.cpp runtime/image.cpp runtime/executor.cpp
  runtime/cpu/cpu_backend.cpp)
set(PARVIS_OPENCL_RUNTIME_SOURCES
  runtime/opencl/cl_status.cpp runtime/opencl/device_selection.cpp runtime/opencl/embedded_kernels.cpp
  runtime/opencl/fault_injection.cpp runtime/opencl/opencl_backend.cpp)
set(PARVIS_MODEL_SOURCES
  models/camera_model.cpp models/kinect_v2_default.cpp models/lut.cpp models/lut_trainer.cpp models/lut_io.cpp
  models/bitbots_lut.cpp models/pose.cpp models/crc32.cpp models/storage_text.cpp models/read_file.cpp
  models/boosted_trees.cpp models/radial_distance_model.cpp models/colour_camera.cpp)
include(ParvisKernels)
parvis_kernel(lut_segment)
parvis_kernel(registration SOURCES kernels/registration_cpu.cpp OPENCL_SOURCES kernels/registration_opencl.cpp)
parvis_kernel(morphology)
parvis_kernel(ccl)
parvis_kernel(label_numbering)
parvis_kernel(region_stats)
parvis_kernel(select_classes)
parvis_kernel(height_histogram)
parvis_kernel(object_points)
parvis_kernel(obstacle_features)
parvis_kernel(gaussian)
parvis_kernel(threshold)
parvis_kernel(field_boundary)
parvis_kernel(region_colour_stats)
parvis_kernel(histogram)
parvis_kernel(integral_image)
parvis_kernel(box_sums)
get_property(PARVIS_KERNEL_SOURCES GLOBAL PROPERTY PARVIS_KERNEL_SOURCES)
set(PARVIS_PIPELINE_SOURCES
  pipelines/ball_detector.cpp pipelines/obstacle_detector.cpp pipelines/perception.cpp
  pipelines/perception_config.cpp pipelines/debug_view.cpp
  pipelines/colour_detector.cpp pipelines/colour_detector_config.cpp pipelines/colour_candidates.cpp
  pipelines/colour_training.cpp pipelines/colour_debug_view.cpp)
# Host-side tracking over the pipelines' detections: no executor, no kernels.
set(PARVIS_TRACKING_SOURCES
  tracking/ball_motion.cpp tracking/ball_tracker.cpp tracking/obstacle_tracker.cpp
  tracking/reference_ball_filter.cpp tracking/measurement_noise.cpp)

add_library(parvis ${PARVIS_RUNTIME_SOURCES} ${PARVIS_MODEL_SOURCES} ${PARVIS_KERNEL_SOURCES}
                   ${PARVIS_PIPELINE_SOURCES} ${PARVIS_TRACKING_SOURCES})
add_library(parvis::parvis ALIAS parvis)

if(PARVIS_WITH_OPENCL)
  include(${PROJECT_SOURCE_DIR}/kernels/kernels.cmake)
  target_sources(parvis PRIVATE ${PARVIS_OPENCL_RUNTIME_SOURCES} ${PARVIS_EMBEDDED_KERNELS_CPP})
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

# The SPEC's float formulas are reproducible only when evaluated as written, without contraction
# into fused multiply-adds. The library's own sources need that; a consumer's code does not, unless
# it calls the CPU bodies of include/parvis/cpu/ itself: it then links parvis::cpu_bodies, which
# carries the flag (parvis's tests and benchmarks do).
add_library(parvis_cpu_bodies INTERFACE)
add_library(parvis::cpu_bodies ALIAS parvis_cpu_bodies)
set_target_properties(parvis_cpu_bodies PROPERTIES EXPORT_NAME cpu_bodies)
target_link_libraries(parvis_cpu_bodies INTERFACE parvis)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(parvis PRIVATE -ffp-contract=off)
  target_compile_options(parvis_cpu_bodies INTERFACE -ffp-contract=off)
endif()

# The version and build configuration as a header, generated, so that a consumer can ask which
# parvis it has and whether it was built with OpenCL.
if(PARVIS_WITH_OPENCL)
  set(PARVIS_CONFIG_OPENCL 1)
else()
  set(PARVIS_CONFIG_OPENCL 0)
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/parvis/version.hpp @ONLY)
target_include_directories(parvis PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)

# The simulator: its own target, so that robot code that does not ask for a ray caster and a YAML
# scene reader does not link them.
add_library(parvis_sim sim/geometry.cpp sim/noise.cpp sim/renderer.cpp sim/rig.cpp sim/scene.cpp sim/scene_yaml.cpp
            sim/sequence.cpp sim/sequence_yaml.cpp)
add_library(parvis::sim ALIAS parvis_sim)
set_target_properties(parvis_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(parvis_sim PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON
                                            VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(parvis_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(parvis_sim PUBLIC parvis PRIVATE TBB::tbb parvis_warnings)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(parvis_sim PRIVATE -ffp-contract=off)
endif()

if(PARVIS_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS parvis parvis_sim parvis_cpu_bodies EXPORT parvisTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS parvis_warnings EXPORT parvisTargets)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/parvis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${PROJECT_BINARY_DIR}/include/parvis/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/parvis)
  install(EXPORT parvisTargets NAMESPACE parvis:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parvis)
  configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/parvis-config.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/parvis-config.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parvis)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/parvis-config-version.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/parvis-config.cmake ${CMAKE_CURRENT_BINARY_DIR}/parvis-config-version.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/parvis)
  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/parvis)

  # pkg-config files for builds without CMake: parvis, and parvis-sim for the simulator. A static
  # library's consumer links oneTBB and OpenCL itself, so they are public requirements then.
  file(RELATIVE_PATH PARVIS_PC_PREFIX_FROM_PC /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" PARVIS_PC_PREFIX_FROM_PC "${PARVIS_PC_PREFIX_FROM_PC}")
  set(pc_private "tbb")
  if(PARVIS_WITH_OPENCL)
    string(APPEND pc_private " OpenCL")
  endif()
  foreach(pc_library parvis parvis_sim)
    string(REPLACE "_" "-" PARVIS_PC_NAME ${pc_library})
    set(PARVIS_PC_LIBRARY ${pc_library})
    if(pc_library STREQUAL "parvis")
      set(PARVIS_PC_REQUIRES "eigen3 opencv4")
      set(PARVIS_PC_DESCRIPTION "Data-parallel vision kernels and detection pipelines for soccer robots (CPU, OpenCL)")
    else()
      set(PARVIS_PC_REQUIRES "parvis = ${PROJECT_VERSION}")
      set(PARVIS_PC_DESCRIPTION "parvis's RGB-D and colour-camera simulator of soccer scenes")
    endif()
    set(PARVIS_PC_PRIVATE_REQUIRES "")
    set(PARVIS_PC_STATIC_LIBS "")
    if(BUILD_SHARED_LIBS)
      set(PARVIS_PC_PRIVATE_REQUIRES ${pc_private})
    else()
      # pkg-config --libs leaves Requires.private out, so the static case lists the libraries.
      set(PARVIS_PC_STATIC_LIBS "-ltbb")
      if(PARVIS_WITH_OPENCL)
        string(APPEND PARVIS_PC_STATIC_LIBS " -lOpenCL")
      endif()
    endif()
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/parvis.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${PARVIS_PC_NAME}.pc @ONLY)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${PARVIS_PC_NAME}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endforeach()
endif()
