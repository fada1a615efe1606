// A minimal board layer for an STM32F401: GPIO for step, direction, enable, trigger, home and
// e-stop; SysTick at the control rate; USART2 for Modbus RTU; a DS18B20 air sensor on a 1-Wire
// pin. Register addresses are the reference manual's (RM0368); nothing here allocates.
#include <stdint.h>

#include "core/controller.hpp"
#include "core/ds18b20.hpp"
#include "core/modbus_slave.hpp"
#include "core/register_bank.hpp"
#include "core/rtu_framer.hpp"
#include "hal/hal.hpp"

namespace {

using namespace phenorig::fw;

struct GpioRegs {
  volatile uint32_t MODER, OTYPER, OSPEEDR, PUPDR, IDR, ODR, BSRR, LCKR, AFR[2];
};
struct UsartRegs {
  volatile uint32_t SR, DR, BRR, CR1, CR2, CR3, GTPR;
};
GpioRegs& GPIOA = *reinterpret_cast<GpioRegs*>(0x40020000);
GpioRegs& GPIOB = *reinterpret_cast<GpioRegs*>(0x40020400);
UsartRegs& USART2 = *reinterpret_cast<UsartRegs*>(0x40004400);
volatile uint32_t& RCC_AHB1ENR = *reinterpret_cast<volatile uint32_t*>(0x40023830);
volatile uint32_t& RCC_APB1ENR = *reinterpret_cast<volatile uint32_t*>(0x40023840);
volatile uint32_t& SYST_CSR = *reinterpret_cast<volatile uint32_t*>(0xE000E010);
volatile uint32_t& SYST_RVR = *reinterpret_cast<volatile uint32_t*>(0xE000E014);
volatile uint32_t& NVIC_ISER1 = *reinterpret_cast<volatile uint32_t*>(0xE000E104);
// The cycle counter (DWT), for the 1-Wire slots' microseconds; DEMCR's TRCENA turns it on.
volatile uint32_t& DEMCR = *reinterpret_cast<volatile uint32_t*>(0xE000EDFC);
volatile uint32_t& DWT_CTRL = *reinterpret_cast<volatile uint32_t*>(0xE0001000);
volatile uint32_t& DWT_CYCCNT = *reinterpret_cast<volatile uint32_t*>(0xE0001004);

constexpr uint32_t kCoreHz = 16'000'000;  // HSI, no PLL: enough for a 1 kHz control loop
constexpr uint32_t kBaud = 19200;
// Pins: PB0 step, PB1 direction, PB2 enable (active low), PB3 trigger, PB4 1-Wire (open drain,
// 4.7 kOhm to 3.3 V; the DS18B20 on its own supply); PA0 home, PA1 e-stop (both active low).
constexpr uint32_t kStep = 0, kDir = 1, kEnable = 2, kTrigger = 3, kOneWire = 4, kHome = 0, kEstop = 1;

void Set(GpioRegs& port, uint32_t pin, bool level) { port.BSRR = level ? (1u << pin) : (1u << (pin + 16)); }

void DelayUs(uint32_t us) {
  const uint32_t start = DWT_CYCCNT, cycles = us * (kCoreHz / 1'000'000);
  while (DWT_CYCCNT - start < cycles) {
  }
}

class Stepper : public hal::StepperDriver {
 public:
  void Step(int8_t direction) override {
    Set(GPIOB, kDir, direction > 0);
    Set(GPIOB, kStep, true);
    DelayUs(1);  // the driver's minimum step pulse
    Set(GPIOB, kStep, false);
  }
  void Enable(bool on) override { Set(GPIOB, kEnable, !on); }
};
class ActiveLowInput : public hal::DigitalIn {
 public:
  explicit ActiveLowInput(uint32_t pin) : pin_(pin) {}
  bool Read() override { return (GPIOA.IDR & (1u << pin_)) == 0; }

 private:
  uint32_t pin_;
};
class TriggerOut : public hal::DigitalOut {
 public:
  void Write(bool level) override { Set(GPIOB, kTrigger, level); }
};

// Interrupts held off inside a slot: a late sample reads the wrong bit. The longest slot is
// 70 us, well inside SysTick's 1 ms (pended, not lost) and a USART byte's 520 us at 19200 baud.
struct NoInterrupts {
  NoInterrupts() { __asm volatile("cpsid i" ::: "memory"); }
  ~NoInterrupts() { __asm volatile("cpsie i" ::: "memory"); }
};

// 1-Wire slots at standard speed, as Maxim's application note 126 times them.
class OneWirePin : public hal::OneWireBus {
 public:
  void BeginReset() override { Low(); }
  bool EndReset() override {
    NoInterrupts quiet;
    Release();
    DelayUs(70);
    return !Line();  // a device pulls the line low for 60-240 us: its presence
  }
  void WriteBit(bool bit) override {
    NoInterrupts quiet;
    Low();
    DelayUs(bit ? 6 : 60);
    Release();
    DelayUs(bit ? 64 : 10);
  }
  bool ReadBit() override {
    NoInterrupts quiet;
    Low();
    DelayUs(6);
    Release();
    DelayUs(9);
    const bool bit = Line();
    DelayUs(55);
    return bit;
  }

 private:
  static void Low() { GPIOB.BSRR = 1u << (kOneWire + 16); }
  static void Release() { GPIOB.BSRR = 1u << kOneWire; }  // open drain: high is let go
  static bool Line() { return (GPIOB.IDR & (1u << kOneWire)) != 0; }
};

Stepper g_stepper;
ActiveLowInput g_home(kHome), g_estop(kEstop);
TriggerOut g_trigger;
OneWirePin g_one_wire;
Ds18b20Reader g_air(g_one_wire);
RegisterBank g_bank;
Controller g_controller(hal::Board{g_stepper, g_home, g_estop, g_trigger, nullptr, &g_air}, g_bank);
ModbusSlave g_slave(g_bank, g_controller);
RtuFramer g_framer(g_slave, 1, kBaud);
volatile uint64_t g_now_us = 0;
volatile bool g_tick_due = false;
uint8_t g_response[RtuFramer::kMaxAdu];

void InitHardware() {
  RCC_AHB1ENR |= 0x3;        // GPIOA, GPIOB clocks
  RCC_APB1ENR |= 1u << 17;   // USART2 clock
  GPIOB.MODER = (GPIOB.MODER & ~0x3FFu) | 0x155u;  // PB0-4 outputs
  GPIOB.OTYPER |= 1u << kOneWire;                   // PB4 open drain ...
  GPIOB.PUPDR = (GPIOB.PUPDR & ~(0x3u << 8)) | (0x1u << 8);  // ... with the weak pull-up beside the external one
  GPIOB.BSRR = 1u << kOneWire;                      // released
  DEMCR |= 1u << 24;  // TRCENA
  DWT_CYCCNT = 0;
  DWT_CTRL |= 1u;     // CYCCNTENA
  GPIOA.PUPDR = (GPIOA.PUPDR & ~0xFu) | 0x5u;    // PA0-1 pull-ups
  GPIOA.MODER = (GPIOA.MODER & ~(0xFu << 4)) | (0xAu << 4);  // PA2/PA3 alternate function
  GPIOA.AFR[0] = (GPIOA.AFR[0] & ~(0xFFu << 8)) | (0x77u << 8);  // AF7 = USART2
  USART2.BRR = kCoreHz / kBaud;
  USART2.CR1 = (1u << 13) | (1u << 12) | (1u << 10) | (1u << 5) | (1u << 3) | (1u << 2);  // UE, 9 bits (8E1), PCE, RXNEIE, TE, RE
  NVIC_ISER1 = 1u << (38 - 32);
  SYST_RVR = kCoreHz / 1000 - 1;
  SYST_CSR = 0x7;  // core clock, interrupt, enable
}

}  // namespace

extern "C" void SysTick_Handler() {
  g_now_us = g_now_us + 1000;
  g_tick_due = true;
}

extern "C" void USART2_IRQHandler() {
  if (USART2.SR & (1u << 5)) g_framer.OnByte(static_cast<uint8_t>(USART2.DR), g_now_us);
}

int main() {
  InitHardware();
  for (;;) {
    if (!g_tick_due) continue;
    g_tick_due = false;
    const uint64_t now = g_now_us;
    g_controller.Tick(now);
    g_air.Poll(now);  // at most one 1-Wire slot per tick
    const size_t n = g_framer.Poll(now, g_response, sizeof g_response);
    if (n > 0) g_controller.NoteTraffic(now);
    for (size_t i = 0; i < n; ++i) {
      while ((USART2.SR & (1u << 7)) == 0) {
      }  // TXE
      USART2.DR = g_response[i];
    }
  }
}
