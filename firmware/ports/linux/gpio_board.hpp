// The controller's board on a Linux single-board computer: step, direction, enable and trigger
// outputs and the home and e-stop inputs on GPIO lines through libgpiod (v1 C++ bindings).
#pragma once
#include <gpiod.hpp>

#include <string>

#include <tl/expected.hpp>

#include "hal/hal.hpp"

namespace phenorig::fw::linux_port {

struct GpioLines {
  std::string chip = "gpiochip0";
  unsigned step = 17, direction = 27, enable = 22, trigger = 23, home = 24, estop = 25;
  bool home_active_low = true;   // a typical NPN proximity switch pulls the line low
  bool estop_active_low = true;  // normally-closed button to ground: open (high) means pressed
  bool enable_active_low = true; // most stepper drivers enable on a low ENA input
};

class GpioBoard : public hal::StepperDriver {
 public:
  // Opens the chip and requests every line; fails with one message naming chip, line and why.
  static tl::expected<std::unique_ptr<GpioBoard>, std::string> Open(const GpioLines& lines);

  void Step(int8_t direction) override;
  void Enable(bool on) override { enable_.set_value(on ? 1 : 0); }

  hal::DigitalIn& home() { return home_in_; }
  hal::DigitalIn& estop() { return estop_in_; }
  hal::DigitalOut& trigger() { return trigger_out_; }

 private:
  class In : public hal::DigitalIn {
   public:
    gpiod::line line;
    bool Read() override { return line.get_value() != 0; }
  };
  class Out : public hal::DigitalOut {
   public:
    gpiod::line line;
    void Write(bool level) override { line.set_value(level ? 1 : 0); }
  };

  GpioBoard() = default;
  gpiod::chip chip_;
  gpiod::line step_, direction_, enable_;
  In home_in_, estop_in_;
  Out trigger_out_;
  int8_t last_direction_ = 0;
};

}  // namespace phenorig::fw::linux_port
