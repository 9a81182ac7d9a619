# Unit tests: one GTest binary, every suite parameterised over the backends this build has, so
# that the test list reads <Suite>.<test>/cpu and <Suite>.<test>/opencl. Folders follow the
# library's floors (src/runtime, models, kernels, pipelines, tracking, sim); robustness holds the classes of
# bad input that cut across them, eval the real-data and paper experiments, tools the readers of parvis_lut.
set(PARVIS_TEST_SOURCES
  support/backends.cpp
  runtime/test_executor.cpp runtime/test_concurrency.cpp runtime/test_memory.cpp runtime/test_opencv_interop.cpp
  models/test_camera_model.cpp models/test_lut.cpp models/test_lut_trainer.cpp models/test_storage_text.cpp
  models/test_boosted_trees.cpp models/test_colour_camera.cpp models/test_pose.cpp
  kernels/test_registration_avx2.cpp kernels/test_ccl_measure.cpp
  pipelines/test_perception.cpp pipelines/test_colour_detector.cpp
  sim/test_sim_geometry.cpp sim/test_sim_noise.cpp sim/test_sim_scene.cpp sim/test_sim_sequence.cpp
  tracking/test_ball_motion.cpp tracking/test_ball_tracker.cpp tracking/test_obstacle_tracker.cpp
  eval/test_paper_experiments.cpp eval/test_real_data_eval.cpp eval/test_obstacle_real_data.cpp
  eval/test_colour_eval.cpp eval/test_tracking_eval.cpp eval/test_detections_json.cpp
  robustness/test_robustness.cpp robustness/test_robustness_limits.cpp
  tools/test_lut_boxes.cpp)
# White-box tests of the OpenCL glue, built only with OpenCL.
set(PARVIS_OPENCL_TEST_SOURCES runtime/test_opencl_runtime.cpp runtime/test_opencl_faults.cpp)

# Every kernel's own test, registered with the kernel (src/cmake/ParvisKernels.cmake).
get_property(PARVIS_KERNEL_TESTS GLOBAL PROPERTY PARVIS_KERNEL_TESTS)
add_executable(parvis_tests ${PARVIS_TEST_SOURCES} ${PARVIS_KERNEL_TESTS})
# calib3d gives the tests cv::projectPoints, the peer of the generic camera model.
find_package(OpenCV QUIET COMPONENTS calib3d)
target_link_libraries(parvis_tests PRIVATE parvis::parvis parvis::cpu_bodies parvis::sim parvis_eval parvis_oracles GTest::gtest
                                           GTest::gtest_main parvis_warnings opencv_calib3d)
# White-box tests (the CPU body of label numbering, the YAML checks, the OpenCL glue) read the
# private headers of src/.
target_include_directories(parvis_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/src)
# Parsing GTest, OpenCV and Eigen took most of each test file's ~5 s compile; parse them once.
target_precompile_headers(parvis_tests PRIVATE <gtest/gtest.h> <opencv2/core.hpp> <opencv2/imgproc.hpp>
                          <Eigen/Geometry> <random> <vector> <string>)
if(PARVIS_WITH_OPENCL)
  target_sources(parvis_tests PRIVATE ${PARVIS_OPENCL_TEST_SOURCES})
  target_link_libraries(parvis_tests PRIVATE OpenCL::OpenCL)
  target_compile_definitions(parvis_tests PRIVATE PARVIS_WITH_OPENCL)
endif()
# The published files the tests check the code against (docs/detections.schema.json).
target_compile_definitions(parvis_tests PRIVATE PARVIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(PARVIS_DATA_DIR)
  target_compile_definitions(parvis_tests PRIVATE PARVIS_DATA_DIR="${PARVIS_DATA_DIR}")
  message(STATUS "parvis: real-data tests read ${PARVIS_DATA_DIR}")
else()
  message(STATUS "parvis: PARVIS_DATA_DIR not set; the real-data tests are not built")
endif()

include(GoogleTest)
# A test that hangs fails after 5 minutes instead of ctest's default 25 (the slowest takes seconds).
gtest_discover_tests(parvis_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)

# The oracles' own hand-worked checks: a wrong oracle would make every comparison meaningless.
add_executable(parvis_oracle_selftest oracles/oracle_selftest.cpp)
target_link_libraries(parvis_oracle_selftest PRIVATE parvis_warnings)
add_test(NAME OracleSelfTest COMMAND parvis_oracle_selftest)
add_executable(parvis_registration_oracle_selftest oracles/registration_oracle_selftest.cpp)
target_link_libraries(parvis_registration_oracle_selftest PRIVATE parvis_warnings)
# They link nothing of parvis, so they do not inherit its C++17 (clang warned of the structured bindings).
target_compile_features(parvis_oracle_selftest PRIVATE cxx_std_17)
target_compile_features(parvis_registration_oracle_selftest PRIVATE cxx_std_17)
target_compile_options(parvis_oracle_selftest PRIVATE -ffp-contract=off)
target_compile_options(parvis_registration_oracle_selftest PRIVATE -ffp-contract=off)
if(PARVIS_DATA_DIR)
  add_test(NAME RegistrationOracleSelfTest
           COMMAND parvis_registration_oracle_selftest ${PARVIS_DATA_DIR}/kinect2_params/kinect_v2_device_a.txt)
endif()

# Every code block of the README and docs/ compiled, the runnable ones run, the YAML ones loaded.
# With the examples: the sanitizer builds leave both out (their time goes to the library's tests).
if(PARVIS_BUILD_EXAMPLES)
  add_subdirectory(docs)
endif()

# The demo on hostile input (a PNG bomb) and under memory caps: an error, never an abort.
if(PARVIS_BUILD_EXAMPLES)
  add_test(NAME DemoErrors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval/demo_errors.sh $<TARGET_FILE:parvis_demo>
                                   ${CMAKE_CURRENT_SOURCE_DIR}/data)
  # The colour-only mode, on a real image and with a trained table when the data is there.
  set(colour_data "")
  if(PARVIS_DATA_DIR)
    set(colour_data ${PARVIS_DATA_DIR}/msl_train)
  endif()
  add_test(NAME DemoColourOnly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval/demo_colour.sh $<TARGET_FILE:parvis_demo>
                                       $<TARGET_FILE:parvis_colour_eval> ${colour_data})
  # The demo's command line: --help, named mistakes, printed defaults, pose checks, real frames.
  add_test(NAME DemoCli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval/demo_cli.sh $<TARGET_FILE:parvis_demo>
                                ${PARVIS_DATA_DIR})
  # Every tool's --help and unknown-option conventions.
  add_test(NAME ToolConventions
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval/tool_conventions.sh $<TARGET_FILE:parvis_demo>
                   $<TARGET_FILE:parvis_colour_eval> $<TARGET_FILE:parvis_real_data_eval>
                   $<TARGET_FILE:parvis_paper_experiments> $<TARGET_FILE:parvis_tracking_eval>
                   $<TARGET_FILE:parvis_lut>)
  # The tracking evaluation tool on one built-in sequence and one sequence file.
  add_test(NAME TrackingEvalCli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval/tracking_eval_cli.sh
                                        $<TARGET_FILE:parvis_tracking_eval>)
  # The table tool: every source kind, info and render on fixtures; Bit-Bots and MSL with the data.
  add_test(NAME LutTool COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_parvis_lut.sh $<TARGET_FILE:parvis_lut>
                                ${CMAKE_CURRENT_SOURCE_DIR}/data/lut_tool ${PARVIS_DATA_DIR})
endif()
