# Finds every dependency and, when one is missing, stops with the Debian package that provides it.

macro(parvis_require found_var what package)
  if(NOT ${found_var})
    message(FATAL_ERROR "parvis: ${what} not found. Install it with: sudo apt-get install ${package}")
  endif()
endmacro()

find_package(Threads REQUIRED)

find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
parvis_require(OpenCV_FOUND "OpenCV (core, imgproc, imgcodecs)" libopencv-dev)

find_package(Eigen3 3.3 QUIET NO_MODULE)
parvis_require(Eigen3_FOUND "Eigen 3" libeigen3-dev)

find_package(TBB QUIET CONFIG)
parvis_require(TBB_FOUND "oneTBB" libtbb-dev)

if(PARVIS_WITH_OPENCL)
  find_package(OpenCL QUIET)
  parvis_require(OpenCL_FOUND "the OpenCL ICD loader and headers" "ocl-icd-opencl-dev opencl-c-headers")
  find_file(PARVIS_OPENCL_HPP CL/opencl.hpp HINTS ${OpenCL_INCLUDE_DIRS})
  parvis_require(PARVIS_OPENCL_HPP "the OpenCL C++ bindings (CL/opencl.hpp)" opencl-clhpp-headers)
endif()

if(PARVIS_BUILD_TESTS)
  find_package(GTest QUIET)
  parvis_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()
if(PARVIS_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  parvis_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()
if(PARVIS_BUILD_EXAMPLES)
  find_package(nlohmann_json 3 QUIET)
  parvis_require(nlohmann_json_FOUND "nlohmann JSON" nlohmann-json3-dev)
endif()

# Warnings for parvis's own targets; consumers never inherit them.
add_library(parvis_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(parvis_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                   -Wold-style-cast -Wcast-align -Woverloaded-virtual)
endif()
