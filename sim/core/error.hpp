#pragma once
// One exception type for bad input: the message is the one-line error a user sees.
#include <stdexcept>
#include <string>

namespace granbeam {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace granbeam
