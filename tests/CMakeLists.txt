# Unit tests: one GTest binary, every suite parameterised over the backends this build has, so
# that the test list reads <Suite>.<test>/cpu and <Suite>.<test>/opencl.
file(GLOB PARVIS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM PARVIS_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_opencl_runtime.cpp)
add_executable(parvis_tests backends.cpp ${PARVIS_TEST_SOURCES})
target_link_libraries(parvis_tests PRIVATE parvis::parvis GTest::gtest GTest::gtest_main parvis_warnings)
target_include_directories(parvis_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/oracles)
if(PARVIS_WITH_OPENCL)
  # White-box tests of the OpenCL glue read the private headers of src/.
  target_sources(parvis_tests PRIVATE test_opencl_runtime.cpp)
  target_include_directories(parvis_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(parvis_tests PRIVATE OpenCL::OpenCL)
  target_compile_definitions(parvis_tests PRIVATE PARVIS_WITH_OPENCL)
endif()
if(PARVIS_DATA_DIR)
  target_compile_definitions(parvis_tests PRIVATE PARVIS_DATA_DIR="${PARVIS_DATA_DIR}")
  message(STATUS "parvis: real-data tests read ${PARVIS_DATA_DIR}")
else()
  message(STATUS "parvis: PARVIS_DATA_DIR not set; the real-data tests are not built")
endif()

include(GoogleTest)
gtest_discover_tests(parvis_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
