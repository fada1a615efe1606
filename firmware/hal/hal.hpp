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
