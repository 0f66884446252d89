#include "firmware/sensor_io.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "firmware/app/realtime.h"

namespace glider::firmware {

SensorIo::SensorIo(drivers::Clock& clock, drivers::Icm20948* imu, drivers::Ms5837* pressure,
                   SensorIoConfig config)
    : clock_(clock), imu_(imu), pressure_(pressure), config_(config) {
  mailbox_.write(state_);
}

SensorIo::~SensorIo() { stop(); }

void SensorIo::start() {
  if (running_.load(std::memory_order_acquire)) {
    throw std::logic_error("SensorIo::start: already running");
  }
  stop_requested_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread(&SensorIo::thread_main, this);
}

void SensorIo::stop() {
  stop_requested_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  running_.store(false, std::memory_order_release);
}

void SensorIo::thread_main() {
  if (config_.realtime_priority > 0) {
    std::string warning;
    realtime_.store(set_thread_fifo(config_.realtime_priority, warning), std::memory_order_release);
  }
  while (!stop_requested_.load(std::memory_order_acquire)) step(config_.idle_sleep_max_us);
}

void SensorIo::run_until(std::int64_t t_end_us) {
  if (running_.load(std::memory_order_acquire)) {
    throw std::logic_error("SensorIo::run_until: the I/O thread is running");
  }
  while (clock_.now_us() < t_end_us) step(t_end_us - clock_.now_us());
}

bool SensorIo::step(std::int64_t max_sleep_us) {
  const std::int64_t now = clock_.now_us();
  if (!started_schedule_) {
    started_schedule_ = true;
    imu_next_us_ = now;
  }
  // The IMU keeps its period; the pressure sensor's state machine fills the gaps. When both are
  // due they take turns, so a slow bus slows both instead of starving the depth.
  const bool imu_due = imu_ != nullptr && now >= imu_next_us_ && now >= imu_->next_due_us();
  const bool pressure_due = pressure_ != nullptr && now >= pressure_->next_due_us();
  if (imu_due && !(pressure_due && last_was_imu_)) {
    last_was_imu_ = true;
    if (now - imu_next_us_ > config_.imu_period_us) {
      ++state_.counters.imu_late;
      imu_next_us_ = now;  // do not try to catch up with a burst of reads
    }
    imu_next_us_ += config_.imu_period_us;
    const int n = imu_->poll();
    for (int i = 0; i < n; ++i) {
      const drivers::ImuSample& s = imu_->batch()[i];
      state_.imu_repeats = (state_.imu_valid && s.raw == state_.imu.raw) ? state_.imu_repeats + 1 : 0;
      state_.imu = s;
      state_.imu_valid = true;
      ++state_.counters.imu_samples;
    }
    ++state_.counters.steps;
    publish();
    return true;
  }
  if (pressure_due) {
    last_was_imu_ = false;
    if (pressure_->poll()) {
      const drivers::PressureSample& s = pressure_->sample();
      state_.pressure_repeats =
          (state_.pressure_valid && s.d1 == state_.pressure.d1 && s.d2 == state_.pressure.d2)
              ? state_.pressure_repeats + 1
              : 0;
      state_.pressure = s;
      state_.depth_m = drivers::depth_from_pressure(s.pressure_pa, config_.depth);
      state_.pressure_valid = true;
      ++state_.counters.pressure_samples;
    }
    ++state_.counters.steps;
    publish();
    return true;
  }
  std::int64_t next = INT64_MAX;
  if (imu_ != nullptr) next = std::min(next, std::max(imu_next_us_, imu_->next_due_us()));
  if (pressure_ != nullptr) next = std::min(next, pressure_->next_due_us());
  const std::int64_t wait = std::clamp<std::int64_t>(next - now, 1, std::max<std::int64_t>(1, max_sleep_us));
  clock_.sleep_us(std::min(wait, config_.idle_sleep_max_us));
  return false;
}

void SensorIo::publish() {
  if (imu_ != nullptr) state_.imu_health = imu_->health();
  if (pressure_ != nullptr) state_.pressure_health = pressure_->health();
  mailbox_.write(state_);
}

SensorSnapshot SensorIo::latest(std::int64_t now_us) const noexcept {
  SensorSnapshot snap;
  static_cast<SensorIoPublished&>(snap) = mailbox_.read();
  snap.now_us = now_us;
  if (snap.imu_valid) {
    snap.imu_age_us = now_us - snap.imu.utime;
    snap.imu_stale = snap.imu_age_us > config_.imu_stale_after_us;
    snap.imu_frozen = snap.imu_repeats >= config_.frozen_after_repeats;
  }
  if (snap.pressure_valid) {
    snap.pressure_age_us = now_us - snap.pressure.utime;
    snap.pressure_stale = snap.pressure_age_us > config_.pressure_stale_after_us;
    snap.pressure_frozen = snap.pressure_repeats >= config_.frozen_after_repeats;
  }
  return snap;
}

}  // namespace glider::firmware
