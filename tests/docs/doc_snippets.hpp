#pragma once
// The table the generated snippet files (extract_snippets.cpp) register into at static
// initialisation, and that parvis_doc_snippets' main walks.

#include <vector>

namespace parvis_doc {

struct CppSnippet {
  const char* name;   // snippet_<page>_<n>
  const char* where;  // <page>:<line of the fence>
  void (*function)();
  bool run;  // ```cpp run: the test calls it; otherwise compiling it is the test
};

struct YamlSnippet {
  const char* name;
  const char* where;
  const char* loader;  // perception-config, colour-config, scene or sequence
  const char* text;
};

std::vector<CppSnippet>& cpp_snippets();
std::vector<YamlSnippet>& yaml_snippets();

struct Registration {
  explicit Registration(const CppSnippet& snippet) { cpp_snippets().push_back(snippet); }
  explicit Registration(const YamlSnippet& snippet) { yaml_snippets().push_back(snippet); }
};

}  // namespace parvis_doc
