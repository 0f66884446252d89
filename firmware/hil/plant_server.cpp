#include "firmware/hil/plant_server.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "firmware/hil/lcm_bridge.h"
#include "firmware/telemetry/truth_msg.h"
#include "glider_msgs/gps_t.hpp"
#include "glider_msgs/hil_i2c_reply_t.hpp"
#include "glider_msgs/vehicle_state_t.hpp"

namespace glider::firmware {
namespace {

std::atomic<bool> g_plant_stop{false};

std::int64_t period_us(double rate_hz) { return static_cast<std::int64_t>(std::llround(1e6 / rate_hz)); }

}  // namespace

void PlantServer::request_stop() { g_plant_stop.store(true, std::memory_order_relaxed); }

PlantServer::PlantServer(const RuntimeConfig& config, const model::VehicleParams& vehicle,
                         const model::GeoOrigin& origin)
    : config_(config),
      world_(clock_, vehicle, config),
      origin_(origin),
      lcm_(config.telemetry.lcm_url),
      sender_(hil_bridge::random_client_id()),
      step_us_(std::max<std::int64_t>(1000, std::llround(config.hil.plant_dt_s * 1e6))),
      truth_period_us_(period_us(config.telemetry.sensor_rate_hz)) {
  if (!lcm_.good()) throw std::runtime_error("glider-plant: LCM cannot open " + config.telemetry.lcm_url);
  lcm_.subscribe(hil_bridge::kI2cRequest, &PlantServer::on_i2c, this);
  lcm_.subscribe(hil_bridge::kCanToPlant, &PlantServer::on_can, this);
}

void PlantServer::on_i2c(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_i2c_request_t* m) {
  ++counters_.i2c_requests;
  glider_msgs::hil_i2c_reply_t r{};
  r.client = m->client;
  r.seq = m->seq;
  drivers::I2cBus& bus = world_.i2c();
  const bool sane = m->address >= 0 && m->address <= 0x7F && m->n_send >= 0 && m->n_recv >= 0 &&
                    static_cast<std::size_t>(m->n_send) <= bus.max_transfer_bytes() &&
                    static_cast<std::size_t>(m->n_recv) <= bus.max_transfer_bytes();
  drivers::I2cStatus status = drivers::I2cStatus::kInvalidArgument;
  if (sane) {
    // The chip answers from the plant's present state, as a real one would.
    step_world(clock_.now_us());
    std::uint8_t recv[256];
    status = bus.transfer(static_cast<std::uint8_t>(m->address), m->send.data(), m->send.size(), recv,
                          static_cast<std::size_t>(m->n_recv));
    if (status == drivers::I2cStatus::kOk) r.recv.assign(recv, recv + m->n_recv);
  } else {
    ++counters_.i2c_refused;
  }
  r.status = static_cast<std::int8_t>(status);
  r.n_recv = static_cast<std::int16_t>(r.recv.size());
  r.utime = clock_.now_us();
  lcm_.publish(hil_bridge::kI2cReply, &r);
}

void PlantServer::on_can(const lcm::ReceiveBuffer*, const std::string&, const glider_msgs::hil_can_frame_t* m) {
  if (m->sender == sender_) return;
  drivers::CanFrame f;
  if (!hil_bridge::from_msg(*m, f)) {
    ++counters_.can_refused;
    return;
  }
  step_world(clock_.now_us());
  if (world_.can_host().send(f) == drivers::CanStatus::kOk) ++counters_.can_to_nodes;
}

void PlantServer::step_world(std::int64_t now_us) {
  if (now_us <= world_.time_us()) return;
  world_.advance_to(now_us);
  if (world_.last_status() != model::StepStatus::kOk) ++counters_.plant_errors;
  // What the nodes put on the bus goes to gliderd.
  drivers::CanFrame f;
  while (world_.can_host().receive(f) == drivers::CanStatus::kOk) {
    if (f.error) continue;
    glider_msgs::hil_can_frame_t m{};
    hil_bridge::to_msg(f, sender_, now_us, m);
    lcm_.publish(hil_bridge::kCanFromPlant, &m);
    ++counters_.can_from_nodes;
  }
}

int PlantServer::run(double duration_s) {
  const std::int64_t start = clock_.now_us();
  const std::int64_t end = duration_s > 0.0 ? start + static_cast<std::int64_t>(duration_s * 1e6)
                                            : std::numeric_limits<std::int64_t>::max();
  std::int64_t next_step = start;
  while (!g_plant_stop.load(std::memory_order_relaxed) && clock_.now_us() < end) {
    const std::int64_t now = clock_.now_us();
    if (now >= next_step) {
      step_world(now);
      next_step = now + step_us_;
      const HilGpsFix fix = world_.gps(now);
      if (fix.valid) {
        glider_msgs::gps_t g{};
        g.utime = now;
        model::local_to_geodetic(origin_, fix.fix.north_east, g.latitude_deg, g.longitude_deg);
        g.north_east[0] = fix.fix.north_east.x();
        g.north_east[1] = fix.fix.north_east.y();
        g.velocity_ne[0] = fix.fix.velocity_ne.x();
        g.velocity_ne[1] = fix.fix.velocity_ne.y();
        g.accuracy = fix.fix.horizontal_accuracy;
        g.valid = true;
        lcm_.publish(hil_bridge::kGps, &g);
        ++counters_.gps_fixes;
      }
      if (now >= next_truth_us_) {
        next_truth_us_ = now + truth_period_us_;
        glider_msgs::vehicle_state_t s{};
        const model::State& x = world_.plant().state();
        fill_truth_msg(x, world_.plant().environment().current(x.position.z()), now, s);
        lcm_.publish("GLIDER_TRUTH", &s);
      }
    }
    const std::int64_t wait_us = std::max<std::int64_t>(0, next_step - clock_.now_us());
    lcm_.handleTimeout(static_cast<int>(std::max<std::int64_t>(1, wait_us / 1000)));
  }
  return 0;
}

}  // namespace glider::firmware
