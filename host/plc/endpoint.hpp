// Where a Modbus device is: tcp://HOST:PORT or rtu:///dev/ttyX?baud=19200&parity=N, each with an
// optional unit=N. The same URL works on the command line and in a rig file.
#pragma once
#include <string>

#include "util/result.hpp"

namespace phenorig::plc {

struct Endpoint {
  enum class Kind { kTcp, kRtu };
  Kind kind = Kind::kTcp;
  std::string host = "127.0.0.1";
  int port = 502;
  std::string device;
  int baud = 19200;
  char parity = 'E';  // the Modbus RTU default frame is 8E1
  int data_bits = 8;
  int stop_bits = 1;
  int unit_id = 1;

  std::string ToUrl() const;
};

Result<Endpoint> ParseEndpoint(const std::string& url);

}  // namespace phenorig::plc
