# One binary, parvis_bench. Names follow <kernel>/<variant>/<W>x<H>[/<case>] with variant cpu,
# opencl, opencv_<what>, memcpy or reference, so ratios are read within one run.
# Every kernel's benchmark is registered with the kernel (src/cmake/ParvisKernels.cmake).
get_property(PARVIS_KERNEL_BENCHMARKS GLOBAL PROPERTY PARVIS_KERNEL_BENCHMARKS)
add_executable(parvis_bench bench_main.cpp support/bench_support.cpp support/masks.cpp ${PARVIS_KERNEL_BENCHMARKS}
                            bench_executor.cpp bench_pipeline.cpp bench_colour_pipeline.cpp bench_sim_render.cpp
                            bench_boosted_trees.cpp bench_tracking.cpp)
target_link_libraries(parvis_bench PRIVATE parvis::parvis parvis::cpu_bodies parvis::sim parvis_eval parvis_oracles benchmark::benchmark
                                           parvis_warnings)
# bench_registration and bench_label_numbering time CPU bodies and plans of src/ directly.
target_include_directories(parvis_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_precompile_headers(parvis_bench PRIVATE <benchmark/benchmark.h> <opencv2/core.hpp> <opencv2/imgproc.hpp>
                          <Eigen/Geometry> <string> <vector>)
if(PARVIS_WITH_OPENCL)
  target_compile_definitions(parvis_bench PRIVATE PARVIS_WITH_OPENCL)
  target_link_libraries(parvis_bench PRIVATE OpenCL::OpenCL)
endif()
# bench_boosted_trees compares with cv::ml::Boost where OpenCV has its ml module (not required).
find_package(OpenCV QUIET COMPONENTS ml)
if(TARGET opencv_ml)
  target_link_libraries(parvis_bench PRIVATE opencv_ml)
  target_compile_definitions(parvis_bench PRIVATE PARVIS_BENCH_OPENCV_ML)
endif()
# bench_tracking compares with cv::KalmanFilter where OpenCV has its video module (not required).
find_package(OpenCV QUIET COMPONENTS video)
if(TARGET opencv_video)
  target_link_libraries(parvis_bench PRIVATE opencv_video)
  target_compile_definitions(parvis_bench PRIVATE PARVIS_BENCH_OPENCV_VIDEO)
endif()
