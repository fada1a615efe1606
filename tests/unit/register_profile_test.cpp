#include <gtest/gtest.h>

#include <set>

#include "plc/register_profile.hpp"
#include "registers.hpp"

namespace phenorig::plc {
namespace {

TEST(RegisterMap, RowsDoNotOverlapAndDefaultsAreInRange) {
  std::set<std::pair<int, int>> used;
  for (const reg::Descriptor& d : reg::kDescriptors) {
    for (int a = d.address; a < d.End(); ++a)
      EXPECT_TRUE(used.insert({static_cast<int>(d.space), a}).second) << d.name << " overlaps at " << a;
    if (d.entries == 1) {
      EXPECT_GE(d.default_value, d.min) << d.name;
      EXPECT_LE(d.default_value, d.max) << d.name;
    }
  }
  EXPECT_EQ(reg::IR_ID_MAGIC, 0);
  EXPECT_EQ(reg::IR_MAP_VERSION, 1);
  EXPECT_EQ(reg::IR_FW_MAJOR, 2);
  EXPECT_EQ(reg::IR_FW_MINOR, 3);
}

TEST(RegisterProfile, DefaultIsTheFirmwareMap) {
  RegisterProfile p;
  EXPECT_EQ(p.Locate(reg::Space::IR, reg::IR_STATE), (Location{reg::Space::IR, reg::IR_STATE}));
}

TEST(RegisterProfile, MovesRegistersAndBlocksByName) {
  RegisterProfile p;
  ASSERT_TRUE(p.Override("IR_STATE", "HR:200"));
  ASSERT_TRUE(p.Override("IR_POSITION_STEPS", "HR:300"));
  ASSERT_TRUE(p.Override("IR_TRIGGER_LOG", "1000"));
  EXPECT_EQ(p.Locate(reg::Space::IR, reg::IR_STATE), (Location{reg::Space::HR, 200}));
  EXPECT_EQ(p.Locate(reg::Space::IR, reg::IR_POSITION_STEPS + 1), (Location{reg::Space::HR, 301}));
  EXPECT_EQ(p.Locate(reg::Space::IR, reg::IR_TRIGGER_LOG + 17), (Location{reg::Space::IR, 1017}));
  EXPECT_EQ(p.Locate(reg::Space::IR, reg::IR_FAULT_CODE), (Location{reg::Space::IR, reg::IR_FAULT_CODE}));
}

TEST(RegisterProfile, RejectsUnknownNamesAndImpossibleMoves) {
  RegisterProfile p;
  EXPECT_NE(p.Override("IR_STAT", "HR:1").error().message.find("unknown register 'IR_STAT'"), std::string::npos);
  EXPECT_NE(p.Override("IR_STATE", "XX:1").error().message.find("IR, HR, CO or DI"), std::string::npos);
  EXPECT_NE(p.Override("DI_HOMED", "HR:5").error().message.find("bit cannot move"), std::string::npos);
  EXPECT_NE(p.Override("IR_STATE", "HR:70000").error().message.find("not an address"), std::string::npos);
}

}  // namespace
}  // namespace phenorig::plc
