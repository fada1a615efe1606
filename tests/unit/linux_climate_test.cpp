// The Linux port's air sensors up to the device boundary: the kernel's w1_slave text as the
// DS18B20 driver writes it, Sensirion's CRC and conversion on the datasheet's own example, the
// poller against a sysfs folder laid out as the kernel lays it out, and a real I2C bus where
// the machine has one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "climate_sensors.hpp"

namespace phenorig::fw::linux_port {
namespace {

TEST(LinuxClimate, TheW1SlaveTextIsReadOnlyWhenItsCrcHolds) {
  EXPECT_EQ(ParseW1Slave("72 01 4b 46 7f ff 0e 10 57 : crc=57 YES\n72 01 4b 46 7f ff 0e 10 57 t=23125\n"), 23125);
  EXPECT_EQ(ParseW1Slave("5e ff 4b 46 7f ff 02 10 e4 : crc=e4 YES\n5e ff 4b 46 7f ff 02 10 e4 t=-10125\n"), -10125);
  EXPECT_FALSE(ParseW1Slave("72 01 4b 46 7f ff 0e 10 57 : crc=00 NO\n72 01 4b 46 7f ff 0e 10 57 t=23125\n")) << "a bad CRC";
  EXPECT_FALSE(ParseW1Slave("50 05 4b 46 7f ff 0c 10 1c : crc=1c YES\n50 05 4b 46 7f ff 0c 10 1c t=85000\n"))
      << "85 C is the power-on value";
  EXPECT_FALSE(ParseW1Slave("")) << "an empty read (the device left the bus)";
}

TEST(LinuxClimate, Sht3xWordsAreCheckedAndConverted) {
  EXPECT_EQ(Sht3xCrc(0xBE, 0xEF), 0x92) << "the datasheet's example";
  // 0x6666 is 40 % of full scale: T = -45 + 175 x 0.4 = 25 C; RH 0x8000 = 50.0008 %.
  const uint8_t good[6] = {0x66, 0x66, Sht3xCrc(0x66, 0x66), 0x80, 0x00, Sht3xCrc(0x80, 0x00)};
  const hal::ClimateReading r = DecodeSht3x(good);
  EXPECT_EQ(r.temperature, hal::SensorStatus::kOk);
  EXPECT_EQ(r.temperature_cdeg, 2500);
  EXPECT_EQ(r.humidity, hal::SensorStatus::kOk);
  EXPECT_EQ(r.humidity_cpct, 5000);
  uint8_t bad[6] = {0x66, 0x66, 0x00, 0x80, 0x00, Sht3xCrc(0x80, 0x00)};
  EXPECT_EQ(DecodeSht3x(bad).temperature, hal::SensorStatus::kFault) << "a corrupted word";
  EXPECT_EQ(DecodeSht3x(bad).humidity, hal::SensorStatus::kOk) << "the other word stands";
}

TEST(LinuxClimate, TheDs18b20IsPolledFromItsSysfsFolderAndFaultsWhenItGoes) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("phenorig-w1-" + std::to_string(getpid())) / "28-0316a2792aff";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "w1_slave") << "72 01 4b 46 7f ff 0e 10 57 : crc=57 YES\n72 01 4b 46 7f ff 0e 10 57 t=23125\n";
  PolledClimate sensor(ClimateReader({"ds18b20", dir.string(), 0x44, 3600}), 3600);
  hal::ClimateReading r = sensor.Read();
  EXPECT_EQ(r.temperature, hal::SensorStatus::kOk);
  EXPECT_EQ(r.temperature_cdeg, 2313) << "23.125 C to the register's 0.01 C";
  EXPECT_EQ(r.humidity, hal::SensorStatus::kAbsent) << "a DS18B20 measures no humidity";
  std::filesystem::remove_all(dir.parent_path());
  sensor.PollNow();
  EXPECT_EQ(sensor.Read().temperature, hal::SensorStatus::kFault) << "configured but gone is a fault, not absent";
  EXPECT_FALSE(ClimateReader({"none", "", 0x44, 10})) << "no sensor: the controller reports absent";
}

TEST(LinuxClimate, ARealSht3xAnswersOnTheI2cBus) {
  const char* bus = std::getenv("PHENORIG_SHT3X_I2C");
  if (bus == nullptr || !std::filesystem::exists(bus))
    GTEST_SKIP() << "no SHT3x on this machine (set PHENORIG_SHT3X_I2C=/dev/i2c-N where one is wired)";
  const hal::ClimateReading r = ClimateReader({"sht3x", bus, 0x44, 10})();
  EXPECT_EQ(r.temperature, hal::SensorStatus::kOk);
  EXPECT_GT(r.temperature_cdeg, -4000);
  EXPECT_LT(r.temperature_cdeg, 6000);
}

}  // namespace
}  // namespace phenorig::fw::linux_port
