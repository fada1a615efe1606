#include "modbus_slave.hpp"

namespace phenorig::fw {

using reg::Space;

namespace {
uint16_t Be16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
void PutBe16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v);
}
// Quantity limits of the Modbus application protocol (V1.1b3, section 6).
constexpr uint16_t kMaxReadBits = 2000;
constexpr uint16_t kMaxReadRegisters = 125;
constexpr uint16_t kMaxWriteBits = 1968;
constexpr uint16_t kMaxWriteRegisters = 123;
constexpr uint16_t kMaxReadWriteWrite = 121;
}  // namespace

Status ModbusSlave::Parse(const uint8_t* pdu, size_t length, Request* r) {
  if (length < 1) return Status::kIllegalValue;
  r->function = pdu[0];
  auto range = [&](Range& out, Space space, size_t at, uint16_t max) {
    out = {space, Be16(pdu + at), Be16(pdu + at + 2), true};
    return out.count >= 1 && out.count <= max;
  };
  switch (r->function) {
    case 1:
    case 2:
    case 3:
    case 4: {
      if (length != 5) return Status::kIllegalValue;
      const bool bits = r->function <= 2;
      const Space space = r->function == 1 ? Space::CO : r->function == 2 ? Space::DI
                                                       : r->function == 3 ? Space::HR : Space::IR;
      return range(r->read, space, 1, bits ? kMaxReadBits : kMaxReadRegisters) ? Status::kOk
                                                                               : Status::kIllegalValue;
    }
    case 5:
    case 6: {
      if (length != 5) return Status::kIllegalValue;
      r->write = {r->function == 5 ? Space::CO : Space::HR, Be16(pdu + 1), 1, true};
      r->data = pdu + 3;
      r->single_coil = r->function == 5;
      if (r->single_coil && Be16(r->data) != 0xFF00 && Be16(r->data) != 0x0000) return Status::kIllegalValue;
      return Status::kOk;
    }
    case 15:
    case 16: {
      if (length < 6) return Status::kIllegalValue;
      const bool bits = r->function == 15;
      if (!range(r->write, bits ? Space::CO : Space::HR, 1, bits ? kMaxWriteBits : kMaxWriteRegisters))
        return Status::kIllegalValue;
      const size_t bytes = bits ? (r->write.count + 7u) / 8u : r->write.count * 2u;
      if (pdu[5] != bytes || length != 6 + bytes) return Status::kIllegalValue;
      r->data = pdu + 6;
      return Status::kOk;
    }
    case 23: {
      if (length < 10) return Status::kIllegalValue;
      if (!range(r->read, Space::HR, 1, kMaxReadRegisters) ||
          !range(r->write, Space::HR, 5, kMaxReadWriteWrite))
        return Status::kIllegalValue;
      if (pdu[9] != r->write.count * 2u || length != 10 + r->write.count * 2u) return Status::kIllegalValue;
      r->data = pdu + 10;
      return Status::kOk;
    }
    default: return Status::kIllegalFunction;
  }
}

Status ModbusSlave::CheckAddresses(const Range& range, bool write) {
  if (!range.present) return Status::kOk;
  if (static_cast<uint32_t>(range.address) + range.count > RegisterBank::Size(range.space))
    return Status::kIllegalAddress;
  for (uint32_t a = range.address; a < static_cast<uint32_t>(range.address) + range.count; ++a) {
    const reg::Descriptor* d = reg::Find(range.space, static_cast<uint16_t>(a));
    if (d == nullptr || (write && d->access != reg::Access::RW)) return Status::kIllegalAddress;
  }
  return Status::kOk;
}

uint16_t ModbusSlave::WrittenWord(const Request& r, uint16_t address) const {
  if (address >= r.write.address && address < r.write.address + r.write.count)
    return Be16(r.data + 2 * (address - r.write.address));
  return bank_.Get(Space::HR, address);
}

Status ModbusSlave::CheckHoldingValues(const Request& r, Refusal* why) const {
  const uint32_t end = static_cast<uint32_t>(r.write.address) + r.write.count;
  for (uint32_t a = r.write.address; a < end; ++a) {
    const auto address = static_cast<uint16_t>(a);
    const reg::Descriptor* d = reg::Find(Space::HR, address);
    int64_t value = WrittenWord(r, address);
    if (d->entries == 1) {
      // Check a register once, at its first touched word, with both halves of 32-bit values.
      if (address != d->address && a != r.write.address) continue;
      const uint16_t hi = WrittenWord(r, d->address);
      switch (d->type) {
        case reg::Type::I16: value = static_cast<int16_t>(hi); break;
        case reg::Type::U32:
        case reg::Type::I32: {
          const uint32_t both = (static_cast<uint32_t>(hi) << 16) | WrittenWord(r, static_cast<uint16_t>(d->address + 1));
          value = d->type == reg::Type::I32 ? static_cast<int64_t>(static_cast<int32_t>(both)) : both;
          break;
        }
        default: value = hi; break;
      }
    }
    if (value < d->min || value > d->max) return Status::kIllegalValue;
    const Status s = controller_.CheckHoldingWrite(d->address, why);
    if (s != Status::kOk) return s;
    if (d->address == reg::HR_COMMAND) {
      const Status c = controller_.CheckCommand(static_cast<uint16_t>(value), why);
      if (c != Status::kOk) return c;
    }
  }
  return Status::kOk;
}

Status ModbusSlave::Check(const uint8_t* pdu, size_t length) {
  Request r;
  const Status s = Parse(pdu, length, &r);
  return s == Status::kOk ? Validate(r) : s;
}

Status ModbusSlave::Validate(const Request& r) {
  Status s = CheckAddresses(r.read, false);
  if (s == Status::kOk) s = CheckAddresses(r.write, true);
  if (s == Status::kOk && r.write.present && r.write.space == Space::HR) {
    Refusal why = Refusal::kNone;
    s = CheckHoldingValues(r, &why);
    if (s == Status::kRefusedInState) bank_.Set(Space::IR, reg::IR_LAST_REFUSAL, static_cast<uint16_t>(why));
  }
  return s;
}

void ModbusSlave::AfterWrites(const uint8_t* pdu, size_t length) {
  Request r;
  if (Parse(pdu, length, &r) != Status::kOk || !r.write.present) return;
  controller_.OnWritten(r.write.space, r.write.address, r.write.count);
}

void ModbusSlave::ApplyWrites(const Request& r) {
  if (!r.write.present) return;
  for (uint16_t i = 0; i < r.write.count; ++i) {
    const auto address = static_cast<uint16_t>(r.write.address + i);
    if (r.write.space == Space::HR)
      bank_.Set(Space::HR, address, Be16(r.data + 2 * i));
    else if (r.single_coil)
      bank_.SetBit(Space::CO, address, r.data[0] == 0xFF);
    else
      bank_.SetBit(Space::CO, address, (r.data[i / 8] >> (i % 8)) & 1);
  }
}

size_t ModbusSlave::BuildResponse(const Request& r, uint8_t* out, size_t capacity) const {
  out[0] = r.function;
  if (r.function == 5 || r.function == 6) {
    PutBe16(out + 1, r.write.address);
    out[3] = r.data[0];
    out[4] = r.data[1];
    return 5;
  }
  if (r.function == 15 || r.function == 16) {
    PutBe16(out + 1, r.write.address);
    PutBe16(out + 3, r.write.count);
    return 5;
  }
  const Range& rd = r.read;
  const bool bits = rd.space == Space::CO || rd.space == Space::DI;
  const size_t bytes = bits ? (rd.count + 7u) / 8u : rd.count * 2u;
  if (2 + bytes > capacity) return 0;
  out[1] = static_cast<uint8_t>(bytes);
  for (size_t i = 0; i < bytes; ++i) out[2 + i] = 0;
  for (uint16_t i = 0; i < rd.count; ++i) {
    const auto address = static_cast<uint16_t>(rd.address + i);
    if (bits)
      out[2 + i / 8] = static_cast<uint8_t>(out[2 + i / 8] | (bank_.GetBit(rd.space, address) ? 1u << (i % 8) : 0u));
    else
      PutBe16(out + 2 + 2 * i, bank_.Get(rd.space, address));
  }
  return 2 + bytes;
}

size_t ModbusSlave::Handle(const uint8_t* pdu, size_t length, uint8_t* response, size_t capacity) {
  if (length < 1 || capacity < kMaxPdu) return 0;
  Request r;
  Status s = Parse(pdu, length, &r);
  if (s == Status::kOk) s = Validate(r);
  if (s != Status::kOk) {
    response[0] = static_cast<uint8_t>(pdu[0] | 0x80);
    response[1] = static_cast<uint8_t>(s);
    return 2;
  }
  BeforeReply();
  ApplyWrites(r);  // FC 23 writes before it reads, as the protocol specifies
  const size_t n = BuildResponse(r, response, capacity);
  if (r.write.present) controller_.OnWritten(r.write.space, r.write.address, r.write.count);
  return n;
}

}  // namespace phenorig::fw
