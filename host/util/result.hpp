// The host's error type: device and file I/O return Result<T> instead of throwing, and every
// Error carries one line a user can act on (what failed, where, and why).
#pragma once
#include <string>
#include <utility>

#include <tl/expected.hpp>

namespace phenorig {

enum class ErrorCode {
  kInvalidArgument,  // the caller asked for something out of range
  kConnection,       // the link could not be opened, or broke and did not come back
  kTimeout,          // the device did not answer in time, after every retry
  kProtocol,         // the device answered something we cannot use (wrong id, bad exception)
  kRefused,          // the device understood and said no (busy, not homed, fault latched)
  kDeviceFault,      // the device latched a fault while working
  kIo,               // a file could not be read or written
  kNotFound,         // what was asked for does not exist (a plant, a scan, a schedule)
};

struct Error {
  ErrorCode code;
  std::string message;
};

template <class T>
using Result = tl::expected<T, Error>;

inline tl::unexpected<Error> Fail(ErrorCode code, std::string message) {
  return tl::unexpected(Error{code, std::move(message)});
}

const char* ErrorCodeName(ErrorCode code);

}  // namespace phenorig
