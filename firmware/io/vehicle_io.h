#pragma once
// The driver side of the runtime, the same in every mode: the IMU and pressure drivers on an I2C
// bus (behind the sensor I/O thread), the actuator and power drivers on a CAN bus. The mode only
// decides which buses these are (Linux or simulated); nothing above this file knows which.
// gather() builds the core's inputs from the newest samples and readings; apply() sends the
// core's setpoints. Neither allocates nor throws.
#include <cstdint>

#include "controller/autopilot_io.h"
#include "drivers/actuators/actuator_limits.h"
#include "drivers/actuators/ballast_pump_driver.h"
#include "drivers/actuators/emergency_surface.h"
#include "drivers/actuators/moving_mass_driver.h"
#include "drivers/actuators/rudder_driver.h"
#include "drivers/can/can_dispatcher.h"
#include "drivers/power/power_monitor.h"
#include "drivers/sensors/icm20948.h"
#include "drivers/sensors/ms5837.h"
#include "firmware/config/runtime_config.h"
#include "firmware/core/core_io.h"
#include "firmware/io/imu_spike_gate.h"
#include "firmware/sensor_io.h"
#include "model/vehicle_params.h"

namespace glider::firmware {

// The actuators' travel and rates from the vehicle file (the model's limits), in the drivers'
// units (ballast as pump volume: m_b = ballast_density V_b).
drivers::VehicleActuatorLimits actuator_limits_from_vehicle(const model::VehicleParams& p);

class VehicleIo {
 public:
  VehicleIo(drivers::Clock& clock, drivers::I2cBus& i2c, drivers::CanBus& can,
            const RuntimeConfig& config, const model::VehicleParams& vehicle);

  SensorIo& sensor_io() { return io_; }

  // Reads the CAN frames waiting (status, heartbeats, power).
  void poll_can();
  // The sensor and actuator part of the core's inputs at tick time now_us (the runtime adds the
  // loop, command and watchdog fields).
  void gather(std::int64_t now_us, CoreInputs& in);
  // Sends the setpoints (and the emergency broadcast while asked for); keeps the links alive.
  void apply(const controller::ActuatorSetpoints& sp);
  // Every actuator to its safe state (shut-down, watchdog): ballast full buoyant, mass aft, rudder centred.
  void safe_state();

  const drivers::MovingMassDriver& moving_mass() const { return mm_; }
  const drivers::BallastPumpDriver& pump() const { return pump_; }
  const drivers::RudderDriver& rudder() const { return rudder_; }
  const drivers::PowerMonitor& power() const { return power_; }
  const SensorSnapshot& last_snapshot() const { return snap_; }
  std::uint64_t imu_spikes_rejected() const { return spike_gate_.rejected(); }
  double ballast_density() const { return ballast_density_; }

 private:
  drivers::Icm20948 imu_;
  drivers::Ms5837 baro_;
  SensorIo io_;
  drivers::CanDispatcher dispatcher_;
  drivers::MovingMassDriver mm_;
  drivers::BallastPumpDriver pump_;
  drivers::RudderDriver rudder_;
  drivers::PowerMonitor power_;
  drivers::EmergencySurfaceSender emergency_;
  double ballast_density_;
  SensorSnapshot snap_;
  std::int64_t last_imu_utime_ = -1;
  ImuSpikeGate spike_gate_;
  std::int64_t last_pressure_utime_ = -1;
  bool emergency_sent_ = false;
  std::int64_t emergency_repeats_ = 0;
};

}  // namespace glider::firmware
