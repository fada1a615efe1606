#include "result.hpp"

namespace phenorig {

const char* ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kConnection: return "connection";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kProtocol: return "protocol";
    case ErrorCode::kRefused: return "refused";
    case ErrorCode::kDeviceFault: return "device fault";
    case ErrorCode::kIo: return "i/o";
    case ErrorCode::kNotFound: return "not found";
  }
  return "error";
}

}  // namespace phenorig
