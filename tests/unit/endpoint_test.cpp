#include <gtest/gtest.h>

#include "plc/endpoint.hpp"

namespace phenorig::plc {
namespace {

TEST(Endpoint, ParsesTcp) {
  auto ep = ParseEndpoint("tcp://10.0.0.5:1502?unit=3");
  ASSERT_TRUE(ep) << ep.error().message;
  EXPECT_EQ(ep->kind, Endpoint::Kind::kTcp);
  EXPECT_EQ(ep->host, "10.0.0.5");
  EXPECT_EQ(ep->port, 1502);
  EXPECT_EQ(ep->unit_id, 3);
  EXPECT_EQ(ParseEndpoint("tcp://plc.local")->port, 502) << "the Modbus TCP port by default";
}

TEST(Endpoint, ParsesRtuWithLineSettings) {
  auto ep = ParseEndpoint("rtu:///dev/ttyUSB0?baud=19200&parity=N&stop=2");
  ASSERT_TRUE(ep) << ep.error().message;
  EXPECT_EQ(ep->device, "/dev/ttyUSB0");
  EXPECT_EQ(ep->baud, 19200);
  EXPECT_EQ(ep->parity, 'N');
  EXPECT_EQ(ep->stop_bits, 2);
  EXPECT_EQ(ParseEndpoint("rtu:///dev/ttyS0")->parity, 'E') << "8E1 is the RTU default";
}

TEST(Endpoint, RejectsWhatItCannotUseWithAReason) {
  EXPECT_NE(ParseEndpoint("http://x").error().message.find("tcp://HOST:PORT"), std::string::npos);
  EXPECT_NE(ParseEndpoint("tcp://h:99999").error().message.find("port '99999'"), std::string::npos);
  EXPECT_NE(ParseEndpoint("rtu://ttyUSB0").error().message.find("absolute path"), std::string::npos);
  EXPECT_NE(ParseEndpoint("rtu:///dev/x?parity=X").error().message.find("parity"), std::string::npos);
  EXPECT_NE(ParseEndpoint("rtu:///dev/x?bauds=9600").error().message.find("unknown option 'bauds'"), std::string::npos);
  EXPECT_NE(ParseEndpoint("tcp://h:1?baud=9600").error().message.find("unknown option 'baud'"), std::string::npos);
  EXPECT_NE(ParseEndpoint("tcp://256.1.1.1:1502").error().message.find("not an IPv4 address"), std::string::npos);
  EXPECT_NE(ParseEndpoint("tcp://10.0.0:1502").error().message.find("not an IPv4 address"), std::string::npos);
  EXPECT_NE(ParseEndpoint("tcp://plc_1:1502").error().message.find("neither an IPv4 address nor a host name"), std::string::npos);
}

}  // namespace
}  // namespace phenorig::plc
