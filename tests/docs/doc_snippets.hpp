#pragma once
// The table the generated snippet files (extract_snippets.cpp) register into at static
// initialisation, and that parvis_doc_snippets' main walks. It includes nothing, so that a
// snippet gets no header it does not include itself.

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

void add(const CppSnippet& snippet);
void add(const YamlSnippet& snippet);

struct Registration {
  explicit Registration(const CppSnippet& snippet) { add(snippet); }
  explicit Registration(const YamlSnippet& snippet) { add(snippet); }
};

}  // namespace parvis_doc
