// paraquad — the errors that reach the command line as exit statuses (SPEC §3).
#pragma once

#include <stdexcept>
#include <string>

namespace paraquad {

/// Bad usage or invalid input: exit status 2. The message names the file and, for a
/// region, the ring and the vertex at fault.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure of paraquad itself (a stage that could not finish, a write that failed):
/// exit status 3.
class InternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace paraquad
