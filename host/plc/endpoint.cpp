#include "endpoint.hpp"

#include <arpa/inet.h>

#include <charconv>

namespace phenorig::plc {

namespace {

Result<int> ParseInt(const std::string& url, const std::string& what, const std::string& text, int lo, int hi) {
  int value = 0;
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || p != end || value < lo || value > hi)
    return Fail(ErrorCode::kInvalidArgument, "'" + url + "': " + what + " '" + text + "' is not a whole number from " +
                                                 std::to_string(lo) + " to " + std::to_string(hi));
  return value;
}

// Applies "key=value&key=value" to ep.
Result<void> ParseQuery(const std::string& url, const std::string& query, Endpoint& ep) {
  size_t start = 0;
  while (start < query.size()) {
    size_t amp = query.find('&', start);
    if (amp == std::string::npos) amp = query.size();
    const std::string item = query.substr(start, amp - start);
    start = amp + 1;
    const auto eq = item.find('=');
    if (eq == std::string::npos) return Fail(ErrorCode::kInvalidArgument, "'" + url + "': '" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const bool rtu = ep.kind == Endpoint::Kind::kRtu;
    if (key == "unit") {
      auto v = ParseInt(url, "unit", value, 0, 255);
      if (!v) return tl::unexpected(v.error());
      ep.unit_id = *v;
    } else if (rtu && key == "baud") {
      auto v = ParseInt(url, "baud", value, 300, 4000000);
      if (!v) return tl::unexpected(v.error());
      ep.baud = *v;
    } else if (rtu && key == "parity") {
      if (value != "N" && value != "E" && value != "O")
        return Fail(ErrorCode::kInvalidArgument, "'" + url + "': parity must be N, E or O, not '" + value + "'");
      ep.parity = value[0];
    } else if (rtu && (key == "stop" || key == "stop_bits")) {
      auto v = ParseInt(url, "stop bits", value, 1, 2);
      if (!v) return tl::unexpected(v.error());
      ep.stop_bits = *v;
    } else if (rtu && (key == "data" || key == "data_bits")) {
      auto v = ParseInt(url, "data bits", value, 7, 8);
      if (!v) return tl::unexpected(v.error());
      ep.data_bits = *v;
    } else {
      return Fail(ErrorCode::kInvalidArgument,
                  "'" + url + "': unknown option '" + key + "' (" + (rtu ? "unit, baud, parity, stop, data" : "unit") + ")");
    }
  }
  return {};
}

// A dotted-decimal IPv4 address (each part 0-255), or a host name of letters, digits, hyphens
// and dots that the resolver is asked at connect time.
Result<void> CheckHost(const std::string& url, const std::string& host) {
  const bool numeric = host.find_first_not_of("0123456789.") == std::string::npos;
  in_addr addr{};
  if (numeric && inet_pton(AF_INET, host.c_str(), &addr) != 1)
    return Fail(ErrorCode::kInvalidArgument, "'" + url + "': '" + host + "' is not an IPv4 address (four numbers 0-255)");
  if (!numeric && (host.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-.") != std::string::npos ||
                   host.size() > 253 || host[0] == '-' || host[0] == '.'))
    return Fail(ErrorCode::kInvalidArgument, "'" + url + "': '" + host + "' is neither an IPv4 address nor a host name");
  return {};
}

}  // namespace

Result<Endpoint> ParseEndpoint(const std::string& url) {
  Endpoint ep;
  std::string rest;
  if (url.rfind("tcp://", 0) == 0) {
    rest = url.substr(6);
  } else if (url.rfind("rtu://", 0) == 0) {
    ep.kind = Endpoint::Kind::kRtu;
    rest = url.substr(6);
  } else {
    return Fail(ErrorCode::kInvalidArgument,
                "'" + url + "' is not a Modbus address: use tcp://HOST:PORT or rtu:///dev/ttyX?baud=19200&parity=E");
  }
  std::string query;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  if (ep.kind == Endpoint::Kind::kTcp) {
    const auto colon = rest.rfind(':');
    ep.host = colon == std::string::npos ? rest : rest.substr(0, colon);
    if (ep.host.empty()) return Fail(ErrorCode::kInvalidArgument, "'" + url + "': no host");
    if (auto ok = CheckHost(url, ep.host); !ok) return tl::unexpected(ok.error());
    if (colon != std::string::npos) {
      auto port = ParseInt(url, "port", rest.substr(colon + 1), 1, 65535);
      if (!port) return tl::unexpected(port.error());
      ep.port = *port;
    }
  } else {
    if (rest.empty() || rest[0] != '/')
      return Fail(ErrorCode::kInvalidArgument, "'" + url + "': the serial device must be an absolute path (rtu:///dev/ttyUSB0)");
    ep.device = rest;
  }
  if (auto ok = ParseQuery(url, query, ep); !ok) return tl::unexpected(ok.error());
  return ep;
}

std::string Endpoint::ToUrl() const {
  if (kind == Kind::kTcp) return "tcp://" + host + ":" + std::to_string(port) + "?unit=" + std::to_string(unit_id);
  return "rtu://" + device + "?baud=" + std::to_string(baud) + "&parity=" + parity + "&stop=" +
         std::to_string(stop_bits) + "&unit=" + std::to_string(unit_id);
}

}  // namespace phenorig::plc
