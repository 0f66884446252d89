#pragma once
// CoreInputs <-> GLIDER_TICK_INPUTS and CoreOutputs -> GLIDER_TICK_OUTPUTS. The round trip of the
// inputs is exact (doubles travel as their IEEE bits), which is what makes replay bit-identical.
#include "firmware/core/core_io.h"
#include "glider_msgs/tick_inputs_t.hpp"
#include "glider_msgs/tick_outputs_t.hpp"

namespace glider::firmware {

void to_msg(const CoreInputs& in, glider_msgs::tick_inputs_t& m);
// false when the message cannot be a tick's inputs (a name too long, an unknown command code).
bool from_msg(const glider_msgs::tick_inputs_t& m, CoreInputs& in);
void to_msg(const CoreOutputs& out, glider_msgs::tick_outputs_t& m);

}  // namespace glider::firmware
