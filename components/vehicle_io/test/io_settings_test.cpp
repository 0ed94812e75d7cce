#include "components/vehicle_io/io_settings.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "framework/can/userspace_can_bus.hpp"

namespace hitch::vehicle_io {
namespace {

constexpr const char* kVehicle = R"(io:
  gps:
    tractor: /dev/gps-tractor
    trailer: /dev/gps-trailer
    baud: 230400
    datum: {lat_deg: 50.864, lon_deg: 4.679, height_m: 60}
  can:
    backend: socketcan
    interface: can0
)";

bool parse(const std::string& text, VehicleIoSettings& out, std::string& error) {
  return parse_vehicle_io_settings(YAML::Load(text)["io"], out, error);
}

TEST(IoSettingsTest, ReadsTheVehiclesSerialLinesAndSocketCan) {
  VehicleIoSettings s;
  std::string error;
  ASSERT_TRUE(parse(kVehicle, s, error)) << error;
  EXPECT_EQ(s.gps.tractor.device_path, "/dev/gps-tractor");
  EXPECT_EQ(s.gps.trailer.baud, 230400);
  EXPECT_DOUBLE_EQ(s.gps.datum.lat_deg, 50.864);
  EXPECT_EQ(s.can.backend, CanBackend::kSocketCan);
  EXPECT_EQ(s.can.interface_name, "can0");
}

TEST(IoSettingsTest, BusOffRecoveryDefaultsToTheDbcRateAndSixteenRestartsPerSecond) {
  VehicleIoSettings s;
  std::string error;
  ASSERT_TRUE(parse(kVehicle, s, error)) << error;
  EXPECT_EQ(s.can.recovery.bit_rate_bps, 500'000u);
  EXPECT_EQ(s.can.recovery.max_restarts, 16u);
  EXPECT_EQ(s.can.recovery.window_ns, 1'000'000'000);
}

TEST(IoSettingsTest, ReadsTheBusOffRecoveryAndRefusesABadOneWithItsLine) {
  VehicleIoSettings s;
  std::string error;
  const std::string base = std::string(kVehicle);
  ASSERT_TRUE(parse(base + "    bitrate: 250000\n    bus_off_restarts: 4\n    bus_off_window_s: 2.5\n", s, error)) << error;
  EXPECT_EQ(s.can.recovery.bit_rate_bps, 250'000u);
  EXPECT_EQ(s.can.recovery.max_restarts, 4u);
  EXPECT_EQ(s.can.recovery.window_ns, 2'500'000'000);
  EXPECT_FALSE(parse(base + "    bitrate: 2000000\n", s, error));
  EXPECT_EQ(error, "line 10: io.can.bitrate: bit_rate_bps must be 10000..1000000");
  EXPECT_FALSE(parse(base + "    bus_off_restarts: 0\n", s, error));
  EXPECT_EQ(error, "line 10: io.can.bus_off_restarts: max_restarts must be 1..32");
  EXPECT_FALSE(parse(base + "    bus_off_window_s: -1\n", s, error));
  EXPECT_EQ(error, "line 10: io.can.bus_off_window_s: must be positive (seconds, up to 3600)");
  EXPECT_FALSE(parse(base + "    bitrate: fast\n", s, error));
  EXPECT_EQ(error, "line 10: io.can.bitrate: must be a number");
}

TEST(IoSettingsTest, StampArrivalGivesBothReceiversAReaderThread) {
  VehicleIoSettings s;
  std::string error;
  std::string text = kVehicle;
  text.replace(text.find("    baud: 230400"), 16, "    baud: 230400\n    stamp: arrival");
  ASSERT_TRUE(parse(text, s, error)) << error;
  EXPECT_TRUE(s.gps.tractor.stamp_at_arrival);
  EXPECT_TRUE(s.gps.trailer.stamp_at_arrival);
  ASSERT_TRUE(parse(kVehicle, s, error)) << error;
  EXPECT_FALSE(s.gps.tractor.stamp_at_arrival);
  text.replace(text.find("arrival"), 7, "sundial");
  EXPECT_FALSE(parse(text, s, error));
  EXPECT_EQ(error, "line 6: io.gps.stamp: 'sundial' is neither arrival nor poll");
}

TEST(IoSettingsTest, RefusesAnUnknownBackendWithItsLine) {
  std::string text = kVehicle;
  text.replace(text.find("socketcan"), 9, "carrier-pigeon");
  VehicleIoSettings s;
  std::string error;
  EXPECT_FALSE(parse(text, s, error));
  EXPECT_EQ(error, "line 8: io.can.backend: 'carrier-pigeon' is neither socketcan nor userspace");
}

TEST(IoSettingsTest, RefusesAMissingReceiverPath) {
  VehicleIoSettings s;
  std::string error;
  EXPECT_FALSE(parse("io:\n  gps:\n    tractor: /dev/a\n    datum: {lat_deg: 0, lon_deg: 0, height_m: 0}\n  can: {backend: socketcan, interface: can0}\n", s, error));
  EXPECT_EQ(error, "line 3: io.gps.trailer: missing");
}

TEST(IoSettingsTest, UserspaceBackendConnectsToTheBroker) {
  const std::string path = (std::filesystem::temp_directory_path() / ("hitch_io_" + std::to_string(::getpid()) + ".sock")).string();
  auto broker = can::CanBroker::open(can::CanBrokerConfig{path, 4, 16, 1});
  ASSERT_NE(broker.broker, nullptr) << broker.error;
  VehicleIoSettings s;
  std::string error;
  ASSERT_TRUE(parse("io:\n  gps: {tractor: /dev/a, trailer: /dev/b, datum: {lat_deg: 0, lon_deg: 0, height_m: 0}}\n"
                    "  can: {backend: userspace, socket: " + path + "}\n", s, error)) << error;
  auto transport = open_can_transport(s.can, error);
  ASSERT_NE(transport, nullptr) << error;
  broker.broker->service(0);
  EXPECT_TRUE(broker.broker->has_client("HITCH_CTRL"));
  std::filesystem::remove(path);
}

TEST(IoSettingsTest, SocketCanOnAMissingInterfaceFailsWithTheReason) {
  CanBackendSettings s;
  s.interface_name = "nosuchcan7";
  std::string error;
  EXPECT_EQ(open_can_transport(s, error), nullptr);
  EXPECT_NE(error.find("SocketCAN nosuchcan7"), std::string::npos) << error;
}

}  // namespace
}  // namespace hitch::vehicle_io
