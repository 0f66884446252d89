// The core's inputs survive the trip through GLIDER_TICK_INPUTS exactly (the IEEE bits of every
// double): replay is bit-identical only if they do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "firmware/telemetry/tick_codec.h"

namespace glider::firmware {
namespace {

CoreInputs random_inputs(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  std::uniform_int_distribution<int> b(0, 1);
  CoreInputs in;
  in.utime = static_cast<std::int64_t>(g() >> 2);
  in.tick = static_cast<std::int64_t>(g() >> 20);
  in.imu_new = b(g);
  in.imu.utime = static_cast<std::int64_t>(g() >> 3);
  for (int i = 0; i < 3; ++i) {
    in.imu.angular_rate[i] = u(g) * 1e-7;
    in.imu.specific_force[i] = u(g);
    in.imu.magnetic_field[i] = u(g) * 1e-12;
  }
  in.imu.mag_fresh = b(g);
  in.imu.valid = b(g);
  in.imu_stale = b(g);
  in.imu_frozen = b(g);
  in.pressure_new = b(g);
  in.pressure.utime = static_cast<std::int64_t>(g() >> 3);
  in.pressure.pressure = u(g);
  in.pressure.temperature = std::numeric_limits<double>::denorm_min();
  in.pressure.valid = b(g);
  in.pressure_stale = b(g);
  in.pressure_frozen = b(g);
  in.gps_new = b(g);
  in.gps.utime = 77;
  in.gps.north_east = {u(g), u(g)};
  in.gps.velocity_ne = {u(g), -0.0};
  in.gps.horizontal_accuracy = u(g);
  in.gps.valid = b(g);
  in.gps.velocity_valid = b(g);
  in.actuators_utime = 5;
  for (int i = 0; i < kActuatorCount; ++i) {
    in.actuator_position[i] = u(g);
    in.actuator_valid[i] = b(g);
    in.actuator_ok[i] = b(g);
  }
  in.battery_voltage = u(g);
  in.battery_valid = b(g);
  in.leak = b(g);
  in.loop_overruns_in_row = static_cast<std::uint32_t>(g() % 1000);
  in.operator_link_age_us = -1;
  in.watchdog_abort = b(g);
  in.command.kind = controller::OperatorCommandKind::kSetParameter;
  std::strcpy(in.command.name.data(), "heading_deg");
  in.command.value = u(g);
  return in;
}

std::vector<std::uint8_t> encode(const CoreInputs& in) {
  glider_msgs::tick_inputs_t m;
  to_msg(in, m);
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

TEST(TickCodec, InputsRoundTripBitForBit) {
  std::mt19937_64 g(7);
  for (int k = 0; k < 500; ++k) {
    const CoreInputs in = random_inputs(g);
    const auto bytes = encode(in);
    glider_msgs::tick_inputs_t m;
    ASSERT_EQ(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
    CoreInputs back;
    ASSERT_TRUE(from_msg(m, back));
    // Re-encoding what came back gives the same bytes: every field made the trip.
    EXPECT_EQ(encode(back), bytes);
    EXPECT_EQ(std::memcmp(&back.imu.specific_force, &in.imu.specific_force, sizeof(double) * 3), 0);
    EXPECT_EQ(std::signbit(back.gps.velocity_ne[1]), true);
  }
}

TEST(TickCodec, ImpossibleInputsAreRefused) {
  glider_msgs::tick_inputs_t m{};
  CoreInputs in;
  m.command = 99;
  EXPECT_FALSE(from_msg(m, in));
  m.command = 0;
  m.command_name = std::string(200, 'x');
  EXPECT_FALSE(from_msg(m, in));
  m.command_name = "";
  m.loop_overruns_in_row = -3;
  EXPECT_FALSE(from_msg(m, in));
}

}  // namespace
}  // namespace glider::firmware
