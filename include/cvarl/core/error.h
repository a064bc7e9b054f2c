// Error types shared by every module, and how the program maps them to exit
// codes (docs/formats.md): InputError -> 2 (bad usage or bad input),
// RunError -> 1 (a run that failed). Every message is one line naming the
// file, line or key at fault.
#pragma once

#include <stdexcept>
#include <string>

namespace cvarl {

// Bad input: a file, a value or a flag the user gave us is wrong. Exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The input was fine but the run could not finish (e.g. a renderer that
// cannot start). Exit code 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cvarl
