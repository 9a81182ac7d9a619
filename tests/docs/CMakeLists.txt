# Every ```cpp and ```yaml block of the README and docs/ is compiled (and some run, every yaml block
# loaded) by parvis_doc_snippets, so that a snippet that stops compiling fails the build (issue 15).
# No precompiled headers here: they would hide a snippet's missing #include.
add_executable(parvis_extract_snippets extract_snippets.cpp)
target_compile_features(parvis_extract_snippets PRIVATE cxx_std_17)
target_link_libraries(parvis_extract_snippets PRIVATE parvis_warnings)

file(GLOB_RECURSE parvis_doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
list(SORT parvis_doc_pages)
set(parvis_doc_sources "")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/snippets)
foreach(page IN ITEMS ${PROJECT_SOURCE_DIR}/README.md ${parvis_doc_pages})
  file(RELATIVE_PATH name ${PROJECT_SOURCE_DIR} ${page})
  string(MAKE_C_IDENTIFIER ${name} id)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/snippets/${id}.cpp)
  add_custom_command(OUTPUT ${generated} COMMAND parvis_extract_snippets ${page} ${name} ${generated}
                     DEPENDS parvis_extract_snippets ${page} COMMENT "Extracting the snippets of ${name}" VERBATIM)
  list(APPEND parvis_doc_sources ${generated})
endforeach()

add_executable(parvis_doc_snippets doc_snippets_main.cpp ${parvis_doc_sources})
target_include_directories(parvis_doc_snippets PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# parvis_eval: the tools' own readers (examples/lut_tool) load the yaml blocks of their pages.
target_link_libraries(parvis_doc_snippets PRIVATE parvis::parvis parvis::sim parvis_eval parvis_warnings)
add_test(NAME DocSnippets COMMAND parvis_doc_snippets)
set_tests_properties(DocSnippets PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 120)

# The extractor on a fixture: the functions and hoisted includes it must write, and the fences it
# must refuse.
add_test(NAME DocSnippetsExtractor
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_extractor.sh $<TARGET_FILE:parvis_extract_snippets>
                 ${CMAKE_CURRENT_SOURCE_DIR}/fixture.md ${CMAKE_CURRENT_BINARY_DIR}/extractor_check)
