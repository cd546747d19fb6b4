/// @file paraquad/error.hpp
/// The exceptions of paraquad's library API. Their messages are the command line's: the
/// file, ring and vertex of a bad region; the option of a bad setting.
#pragma once

#include <stdexcept>
#include <string>

#include "paraquad/export.hpp"

namespace paraquad {
inline namespace api {

/// Base of every error the library throws: an internal failure (the command line's exit
/// status 3), or one of the more precise kinds below.
class PARAQUAD_API Error : public std::runtime_error {
 public:
  /// An error with `message` as what().
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Bad options, a missing or unreadable file (the command line's exit status 2).
class PARAQUAD_API InvalidInput : public Error {
 public:
  /// An error with `message` as what().
  explicit InvalidInput(const std::string& message) : Error(message) {}
};

/// A region that cannot be read or is not valid (SPEC §1.1): the message names the file (or
/// the rings' name), the ring and the vertex, as the command line's does.
class PARAQUAD_API InvalidRegion : public InvalidInput {
 public:
  /// An error with `message` as what().
  explicit InvalidRegion(const std::string& message) : InvalidInput(message) {}
};

}  // namespace api
}  // namespace paraquad
