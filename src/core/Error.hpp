#pragma once
#include <stdexcept>
#include <string>

namespace hf {

// Bad input: a scene value, a command-line option. The message is already in
// the user-facing form "file:line: key: message".
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A run that cannot go on: NaN in the state, a divergence guard, a bad file.
class RunError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace hf
