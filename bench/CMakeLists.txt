# One binary, parvis_bench. Names follow <kernel>/<variant>/<W>x<H>[/<case>] with variant cpu,
# opencl, opencv_<what>, memcpy or reference, so ratios are read within one run.
file(GLOB PARVIS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(parvis_bench bench_main.cpp bench_support.cpp ${PARVIS_BENCH_SOURCES})
target_link_libraries(parvis_bench PRIVATE parvis::parvis benchmark::benchmark parvis_warnings)
target_include_directories(parvis_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_precompile_headers(parvis_bench PRIVATE <benchmark/benchmark.h> <opencv2/core.hpp> <opencv2/imgproc.hpp>
                          <Eigen/Geometry> <string> <vector>)
if(PARVIS_WITH_OPENCL)
  target_compile_definitions(parvis_bench PRIVATE PARVIS_WITH_OPENCL)
endif()
