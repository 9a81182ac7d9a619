#pragma once
// The one exception type of parvis. Every message names the argument and what was wrong with it.

#include <stdexcept>
#include <string>

namespace parvis {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

[[noreturn]] void throw_error(const std::string& message);

// Throws "<function>: <argument> <problem>" unless the condition holds.
inline void require(bool condition, const char* function, const char* argument, const std::string& problem) {
  if (!condition) throw_error(std::string(function) + ": " + argument + " " + problem);
}

}  // namespace detail
}  // namespace parvis
