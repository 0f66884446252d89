// The runtime config is refused before anything moves, naming the file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "firmware/config/runtime_config.h"

namespace glider::firmware {
namespace {

const std::string kGood =
    "vehicle: v.yaml\n"
    "mission: m.yaml\n"
    "loop: {rate_hz: 50}\n"
    "sensors: {imu_address: 0x69, imu_mounting_deg: {roll: 180, pitch: 0, yaw: 0}}\n";

std::string error_of(const std::string& text) {
  try {
    parse_runtime_config(text, "/etc/gliderd/test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RuntimeConfig, GoodFileLoadsAndResolvesPathsFromItsFolder) {
  const RuntimeConfig c = parse_runtime_config(kGood, "/etc/gliderd/test.yaml");
  EXPECT_EQ(c.vehicle_file, "/etc/gliderd/v.yaml");
  EXPECT_EQ(c.mission_file, "/etc/gliderd/m.yaml");
  EXPECT_EQ(c.sensors.imu_address, 0x69);
  EXPECT_DOUBLE_EQ(c.sensors.imu_mounting_roll_deg, 180.0);
  EXPECT_EQ(c.mode, RunMode::kHil);
}

TEST(RuntimeConfig, UnknownKeyIsRefusedWithItsPathAndLine) {
  const std::string e = error_of(kGood + "loop2: {}\n");
  EXPECT_NE(e.find("test.yaml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("loop2: unknown key"), std::string::npos) << e;
  const std::string n = error_of("vehicle: v\nmission: m\nloop: {rate: 50}\n");
  EXPECT_NE(n.find("loop.rate: unknown key"), std::string::npos) << n;
}

TEST(RuntimeConfig, KeyGivenTwiceIsRefused) {
  const std::string e = error_of("vehicle: a.yaml\nmission: m.yaml\nvehicle: b.yaml\n");
  EXPECT_NE(e.find("test.yaml:3: vehicle: key given twice (first at line 1)"), std::string::npos) << e;
}

TEST(RuntimeConfig, OutOfRangeValuesAreRefusedWithTheRange) {
  EXPECT_NE(error_of(kGood + "telemetry: {estimate_rate_hz: 500}\n").find("telemetry.estimate_rate_hz"),
            std::string::npos);
  const std::string e = error_of("vehicle: v\nmission: m\nloop: {rate_hz: 0}\n");
  EXPECT_NE(e.find("loop.rate_hz: value 0 outside [1, 1000]"), std::string::npos) << e;
  EXPECT_NE(error_of("vehicle: v\nmission: m\nsensors: {imu_address: 0x50}\n").find("sensors.imu_address"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: v\nmission: m\nloop: {rate_hz: .nan}\n").find("loop.rate_hz"), std::string::npos);
  EXPECT_NE(error_of("vehicle: v\nmission: m\nloop: {rate_hz: fast}\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("vehicle: v\nmission: m\nmode: sim\n").find("mode: 'sim' is not one of hw, hil"),
            std::string::npos);
  EXPECT_NE(error_of("vehicle: v\nmission: m\nloop: {rate_hz: 50, watchdog_timeout_s: 0.02}\n")
                .find("two loop periods"),
            std::string::npos);
}

TEST(RuntimeConfig, MissingVehicleOrMissionAndMalformedYamlAreRefused) {
  EXPECT_NE(error_of("mission: m\n").find("vehicle: missing"), std::string::npos);
  EXPECT_NE(error_of("vehicle: v\n").find("mission: missing"), std::string::npos);
  EXPECT_NE(error_of("vehicle: [v\n").find("malformed YAML"), std::string::npos);
  EXPECT_NE(error_of("- a\n- b\n").find("mapping"), std::string::npos);
  EXPECT_NE(error_of("vehicle: v\nmission: m\ntelemetry: {lcm_url: \"tcp://x\"}\n").find("udpm"),
            std::string::npos);
}

TEST(RuntimeConfig, EstimatorSectionErrorsNameTheFile) {
  const std::string e = error_of(kGood + "estimator: {no_such_key: 1}\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_key"), std::string::npos) << e;
}

TEST(RuntimeConfig, OnlyRegularFilesOfSaneSizeAreRead) {
  EXPECT_THROW(load_runtime_config("/dev/zero"), ConfigError);
  EXPECT_THROW(load_runtime_config("/tmp"), ConfigError);
  EXPECT_THROW(load_runtime_config("/nonexistent/gliderd.yaml"), ConfigError);
}

TEST(RuntimeConfig, ShippedConfigsLoad) {
  const std::string src = GLIDER_SOURCE_DIR;
  EXPECT_NO_THROW(load_runtime_config(src + "/firmware/config/hil.yaml"));
  const RuntimeConfig hw = load_runtime_config(src + "/firmware/config/gliderd.yaml");
  EXPECT_EQ(hw.mode, RunMode::kHardware);
}

}  // namespace
}  // namespace glider::firmware
