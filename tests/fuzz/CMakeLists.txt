# libFuzzer harnesses (clang only): configure with the "fuzz" preset, run each binary with its
# corpus folder, e.g. build-fuzz/tests/fuzz/fuzz_lut_file -max_total_time=30 tests/fuzz/corpus/fuzz_lut_file
file(GLOB PARVIS_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source IN LISTS PARVIS_FUZZERS)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # parvis_eval: fuzz_lut_tool_readers reads with the parvis_lut tool's own headers.
  target_link_libraries(${name} PRIVATE parvis::parvis parvis::cpu_bodies parvis::sim parvis_oracles parvis_eval)
  # fuzz_storage_text drives the private YAML check of src/models directly.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
