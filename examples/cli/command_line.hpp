#pragma once
// The argument parser of parvis's command-line tools, so that every tool keeps the same conventions:
//  - `--help` (or -h) prints the usage to stdout and exits 0;
//  - an unknown option, a missing value, a stray word or an option given twice is named on stderr,
//    with a pointer to --help, and exits 2;
//  - `--name value` and `--name=value` both work;
//  - defaults the tool assumes are printed once, on stdout, by `note_default`, so that a run on
//    someone's own data never rests on a value they did not see.
// Written here rather than taken from cv::CommandLineParser, which accepts unknown keys silently,
// and to avoid a new package (CLI11, cxxopts) for what is a hundred lines.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

namespace parvis_cli {

class CommandLine {
 public:
  // `usage` is the synopsis after the program's name; `summary` a paragraph above the options.
  CommandLine(std::string program, std::string usage, std::string summary)
      : program_(std::move(program)), usage_(std::move(usage)), summary_(std::move(summary)) {}

  // An option taking one value, stored in `target` (which keeps its value when the option is absent).
  void value(const std::string& name, const std::string& value_name, std::string& target, const std::string& help) {
    options_.push_back({name, value_name, help, &target, nullptr, nullptr});
  }
  // An option that may be given several times; every value is appended.
  void values(const std::string& name, const std::string& value_name, std::vector<std::string>& target,
              const std::string& help) {
    options_.push_back({name, value_name, help, nullptr, &target, nullptr});
  }
  // An option without a value.
  void flag(const std::string& name, bool& target, const std::string& help) {
    options_.push_back({name, "", help, nullptr, nullptr, &target});
  }

  // Parses argv. Returns the exit code the tool should return now (0 after --help, 2 after a
  // mistake, said on stderr), or nothing when the tool should go on.
  std::optional<int> parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string word = argv[i];
      if (word == "--help" || word == "-h") {
        print_help(stdout);
        return 0;
      }
      if (word.rfind("--", 0) != 0) return mistake("unexpected argument '" + word + "' (options start with --)");
      std::optional<std::string> inline_value;
      if (const auto equals = word.find('='); equals != std::string::npos) {
        inline_value = word.substr(equals + 1);
        word = word.substr(0, equals);
      }
      Option* option = find(word);
      if (!option) return mistake("unknown option '" + word + "'");
      if (option->given && !option->list) return mistake("option '" + word + "' is given twice");
      option->given = true;
      if (option->flag) {
        if (inline_value) return mistake("option '" + word + "' takes no value");
        *option->flag = true;
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argc) return mistake("option '" + word + "' needs a value (" + option->value_name + ")");
        inline_value = argv[++i];
      }
      if (option->text)
        *option->text = *inline_value;
      else
        option->list->push_back(*inline_value);
    }
    return std::nullopt;
  }

  // Whether the option was on the command line (not merely defaulted).
  bool given(const std::string& name) const {
    for (const auto& o : options_)
      if (o.name == name) return o.given;
    return false;
  }

  void print_help(std::FILE* out) const {
    std::fprintf(out, "usage: %s %s\n\n%s\n\noptions:\n", program_.c_str(), usage_.c_str(), summary_.c_str());
    for (const auto& o : options_) {
      std::string head = "  " + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
      if (o.list) head += " (repeatable)";
      std::fprintf(out, "%-34s %s\n", head.c_str(), indent(o.help).c_str());
    }
    std::fprintf(out, "  %-32s %s\n", "--help", "this text");
  }

  // Prints "<program>: assuming <what>" once, for a value the user did not give.
  void note_default(const std::string& what) const { std::printf("%s: assuming %s\n", program_.c_str(), what.c_str()); }

  const std::string& program() const { return program_; }

  // An integer option's value in [lo, hi]; otherwise names the option on stderr and gives exit code 2.
  std::optional<int> integer(const std::string& name, const std::string& text, int lo, int hi, int& target) const {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
      return mistake("option '" + name + "' takes an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'");
    target = static_cast<int>(v);
    return std::nullopt;
  }

 private:
  struct Option {
    std::string name, value_name, help;
    std::string* text;
    std::vector<std::string>* list;
    bool* flag;
    bool given = false;
  };

  Option* find(const std::string& name) {
    for (auto& o : options_)
      if (o.name == name) return &o;
    return nullptr;
  }

  int mistake(const std::string& problem) const {
    std::fprintf(stderr, "%s: %s; see %s --help\n", program_.c_str(), problem.c_str(), program_.c_str());
    return 2;
  }

  // Continuation lines of a help text line up under its first line.
  static std::string indent(const std::string& help) {
    std::string out;
    for (char c : help) {
      out += c;
      if (c == '\n') out += std::string(35, ' ');
    }
    return out;
  }

  std::string program_, usage_, summary_;
  std::vector<Option> options_;
};

// Runs a tool's work and turns what it throws into the tools' convention: "error: <what>" on
// stderr and exit code 1. parvis throws only parvis::Error; OpenCV's image codecs and the standard
// library throw their own (a PNG whose header declares 60000x60000 pixels, a full disk, no memory).
template <typename Work>
int exit_code_of(const Work& work) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace parvis_cli
