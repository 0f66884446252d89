#pragma once
// HIL with an external plant (glider-plant, its own process): the channels that carry the vehicle's
// buses over LCM, and the ids that tell one bus client from another. gliderd's drivers sit on
// LcmI2cBus / LcmCanBus (lcm_i2c_bus.h, lcm_can_bus.h) exactly as on the Linux buses; the plant
// side is PlantServer (plant_server.h). Everything above the buses is the code the vehicle runs.
#include <cstdint>

#include "drivers/can/can_frame.h"
#include "glider_msgs/hil_can_frame_t.hpp"

namespace glider::firmware::hil_bridge {

inline constexpr const char* kI2cRequest = "HIL_I2C_REQUEST";   // hil_i2c_request_t, gliderd -> plant
inline constexpr const char* kI2cReply = "HIL_I2C_REPLY";       // hil_i2c_reply_t, plant -> gliderd
inline constexpr const char* kCanToPlant = "HIL_CAN_TO_PLANT";  // hil_can_frame_t, gliderd's ports
inline constexpr const char* kCanFromPlant = "HIL_CAN_FROM_PLANT";  // hil_can_frame_t, the nodes
inline constexpr const char* kGps = "HIL_GPS";                  // gps_t, the simulated receiver

// A random, non-zero id per bus client (a port ignores its own frames, a client the replies to
// others). Two clients drawing the same id is a 1 in 2^31 chance per pair.
std::int32_t random_client_id();

// A CAN frame as it travels (hil_can_frame_t) and back. from_msg is false for what no bus can
// carry (id or dlc out of range, negative fields).
void to_msg(const drivers::CanFrame& f, std::int32_t sender, std::int64_t utime, glider_msgs::hil_can_frame_t& m);
bool from_msg(const glider_msgs::hil_can_frame_t& m, drivers::CanFrame& f);

}  // namespace glider::firmware::hil_bridge
