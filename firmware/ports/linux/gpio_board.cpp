#include "gpio_board.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

namespace phenorig::fw::linux_port {

tl::expected<std::unique_ptr<GpioBoard>, std::string> GpioBoard::Open(const GpioLines& l) {
  std::unique_ptr<GpioBoard> b(new GpioBoard());
  try {
    b->chip_.open(l.chip, gpiod::chip::OPEN_LOOKUP);
  } catch (const std::system_error& e) {
    return tl::unexpected("GPIO chip '" + l.chip + "' not found (" + e.code().message() +
                          "): this machine has no such chip; check [gpio] chip in the board file or run turntable-sim");
  }
  auto request = [&](gpiod::line& line, unsigned offset, const char* name, int direction, bool active_low)
      -> tl::expected<void, std::string> {
    try {
      line = b->chip_.get_line(offset);
      std::bitset<32> flags;
      if (active_low) flags = gpiod::line_request::FLAG_ACTIVE_LOW;
      line.request({"phenorig-turntable", direction, flags}, 0);
    } catch (const std::exception& e) {
      return tl::unexpected("GPIO line " + std::to_string(offset) + " (" + name + ") on " + l.chip + ": " + e.what());
    }
    return {};
  };
  using R = gpiod::line_request;
  for (auto r : {request(b->step_, l.step, "step", R::DIRECTION_OUTPUT, false),
                 request(b->direction_, l.direction, "direction", R::DIRECTION_OUTPUT, false),
                 request(b->enable_, l.enable, "enable", R::DIRECTION_OUTPUT, l.enable_active_low),
                 request(b->trigger_out_.line, l.trigger, "trigger", R::DIRECTION_OUTPUT, false),
                 request(b->home_in_.line, l.home, "home", R::DIRECTION_INPUT, l.home_active_low),
                 request(b->estop_in_.line, l.estop, "estop", R::DIRECTION_INPUT, !l.estop_active_low)})
    if (!r) return tl::unexpected(r.error());
  return b;
}

void GpioBoard::Step(int8_t direction) {
  if (direction != last_direction_) {
    direction_.set_value(direction > 0 ? 1 : 0);
    last_direction_ = direction;
  }
  // Two syscalls apart give a pulse of a few microseconds, above the 1-2.5 us most drivers need.
  step_.set_value(1);
  step_.set_value(0);
}

}  // namespace phenorig::fw::linux_port
