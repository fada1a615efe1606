// The Modbus server side of the controller, at the PDU level (function code and data, no
// address byte, no CRC, no MBAP header): the framing belongs to the transport.
//
// Two ways in, one set of rules:
//  - ports with libmodbus (sim, linux): Check() the request, BeforeReply(), let modbus_reply()
//    serve it from the bank's arrays, then AfterWrites();
//  - the MCU port and the fuzzer: Handle(), which does the same and also builds the response.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "controller.hpp"
#include "protocol.hpp"
#include "register_bank.hpp"

namespace phenorig::fw {

class ModbusSlave {
 public:
  static constexpr size_t kMaxPdu = 253;

  ModbusSlave(RegisterBank& bank, Controller& controller) : bank_(bank), controller_(controller) {}

  // Whether the request is well formed, addresses the map, carries legal values and is allowed
  // in the current state. It changes nothing but IR LAST_REFUSAL.
  Status Check(const uint8_t* pdu, size_t length);
  void BeforeReply() { controller_.SyncRegisters(); }
  // The bank now holds the request's writes: let the controller act on them.
  void AfterWrites(const uint8_t* pdu, size_t length);

  // Serves one request completely. Returns the response length (0: nothing to send).
  size_t Handle(const uint8_t* pdu, size_t length, uint8_t* response, size_t capacity);

 private:
  struct Range {
    reg::Space space = reg::Space::HR;
    uint16_t address = 0;
    uint16_t count = 0;
    bool present = false;
  };
  struct Request {
    uint8_t function = 0;
    Range read;
    Range write;
    const uint8_t* data = nullptr;  // written values as they are on the wire
    bool single_coil = false;       // FC 5 sends 0xFF00 / 0x0000, not packed bits
  };

  static Status Parse(const uint8_t* pdu, size_t length, Request* request);
  Status Validate(const Request& request);
  static Status CheckAddresses(const Range& range, bool write);
  Status CheckHoldingValues(const Request& request, Refusal* why) const;
  uint16_t WrittenWord(const Request& request, uint16_t address) const;
  void ApplyWrites(const Request& request);
  size_t BuildResponse(const Request& request, uint8_t* response, size_t capacity) const;

  RegisterBank& bank_;
  Controller& controller_;
};

}  // namespace phenorig::fw
