#include "parvis/error.hpp"

namespace parvis::detail {

void throw_error(const std::string& message) {
  throw Error("parvis: " + message);
}

}  // namespace parvis::detail
