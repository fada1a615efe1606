// The few things the controller core needs from a board. Each port (sim, linux, mcu) implements
// them; the core never sees a pin number, a device file or an OS call.
//
// No virtual destructors: a deleting destructor would drag operator delete into the freestanding
// MCU image, and nothing ever deletes a board object through these interfaces.
#pragma once
#include <stdint.h>

namespace phenorig::fw::hal {

// One microstep in a direction (+1 or -1). Called from the control tick, so it must be quick.
class StepperDriver {
 public:
  virtual void Step(int8_t direction) = 0;
  virtual void Enable(bool on) = 0;

 protected:
  ~StepperDriver() = default;
};

class DigitalIn {
 public:
  virtual bool Read() = 0;

 protected:
  ~DigitalIn() = default;
};

class DigitalOut {
 public:
  virtual void Write(bool level) = 0;

 protected:
  ~DigitalOut() = default;
};

// An encoder or any other measure of where the table really is, in the same microsteps as the
// commanded position. Optional: without one the following-error check is off.
class PositionFeedback {
 public:
  virtual int64_t MeasuredSteps() = 0;

 protected:
  ~PositionFeedback() = default;
};

// Microseconds since start, never going backwards.
class MonotonicClock {
 public:
  virtual uint64_t NowUs() = 0;

 protected:
  ~MonotonicClock() = default;
};

// Air temperature (and humidity, where the sensor has it) beside the plants: the rig's own log
// for thermal time. Read() returns the latest reading the port holds and must be quick; a slow
// bus (a DS18B20's 750 ms conversion) is read by the port in the background.
enum class SensorStatus : uint8_t { kOk = 0, kAbsent = 1, kFault = 2 };
struct ClimateReading {
  SensorStatus temperature = SensorStatus::kAbsent;
  int16_t temperature_cdeg = 0;  // 0.01 degree Celsius
  SensorStatus humidity = SensorStatus::kAbsent;
  uint16_t humidity_cpct = 0;    // 0.01 % relative humidity
};

class ClimateSensor {
 public:
  virtual ClimateReading Read() = 0;

 protected:
  ~ClimateSensor() = default;
};

// A 1-Wire bus on one open-drain pin (a DS18B20 on a microcontroller without the kernel's w1
// driver). Each call is one of the bus's time slots, its microsecond timing the port's to keep
// (interrupts held off inside the slot's sampling window): a reset is split in two so that its
// 480 us low phase needs no busy wait, the caller coming back at least 480 us later.
class OneWireBus {
 public:
  virtual void BeginReset() = 0;        // pull the line low
  virtual bool EndReset() = 0;          // release it; true when a device answered (presence pulse)
  virtual void WriteBit(bool bit) = 0;  // one write slot
  virtual bool ReadBit() = 0;           // one read slot: the bit the device sends

 protected:
  ~OneWireBus() = default;
};

// Everything the controller drives or reads. feedback and climate may be null.
struct Board {
  StepperDriver& stepper;
  DigitalIn& home_sensor;
  DigitalIn& estop;  // true while pressed
  DigitalOut& trigger;
  PositionFeedback* feedback;
  ClimateSensor* climate = nullptr;
};

}  // namespace phenorig::fw::hal
