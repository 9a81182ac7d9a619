#pragma once
// The one exception type of parvis. Every message names the argument and what was wrong with it.

#include <stdexcept>
#include <string>
#include <type_traits>

namespace parvis {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

[[noreturn]] void throw_error(const std::string& message);

// Throws "<function>: <argument> <problem>" unless the condition holds. Kernels validate on every
// frame, so the message must cost nothing while the condition holds: pass a literal, or a callable
// that builds the message, e.g. [&] { return "is " + std::to_string(n); }, never a std::string
// built before the call (its allocation would be paid on every frame).
inline void require(bool condition, const char* function, const char* argument, const char* problem) {
  if (!condition) throw_error(std::string(function) + ": " + argument + " " + problem);
}
inline void require(bool condition, const char* function, const char* argument, const std::string& problem) {
  if (!condition) throw_error(std::string(function) + ": " + argument + " " + problem);
}
template <typename MakeProblem,
          typename = std::enable_if_t<std::is_convertible_v<std::invoke_result_t<const MakeProblem&>, std::string>>>
inline void require(bool condition, const char* function, const char* argument, const MakeProblem& make_problem) {
  if (!condition) throw_error(std::string(function) + ": " + argument + " " + std::string(make_problem()));
}

}  // namespace detail
}  // namespace parvis
