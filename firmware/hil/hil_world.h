#pragma once
// The simulated world of HIL: the plant of model/ and everything the drivers talk to. The plant's
// truth feeds the register-level ICM-20948/AK09916 and MS5837 emulators on a simulated I2C bus and
// the actuator node emulators on a simulated CAN bus; the plant flies the positions the emulated
// mechanisms really have (never the commands). The runtime's drivers sit on i2c() and can_host()
// exactly as they sit on the Linux buses on the vehicle. At the surface it gives GPS fixes.
#include <cstdint>
#include <random>

#include "drivers/sim/can_actuator_nodes.h"
#include "drivers/sim/i2c_sim_bus.h"
#include "drivers/sim/icm20948_emulator.h"
#include "drivers/sim/ms5837_emulator.h"
#include "drivers/sensors/imu_mounting.h"
#include "estimator/estimator.h"
#include "firmware/config/runtime_config.h"
#include "model/plant.h"

namespace glider::firmware {

class FaultInjector;

// Offsets added to the truth the sensor emulators are fed (fault injection: spikes, a magnet near
// the compass). Body axes, SI; zero when no fault is active.
struct HilSensorOffsets {
  double pressure_pa = 0.0;
  Eigen::Vector3d angular_rate_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d specific_force_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d magnetic_field_t = Eigen::Vector3d::Zero();
};

struct HilGpsFix {
  bool valid = false;
  estimator::GpsMeasurement fix;
};

class HilWorld {
 public:
  // Throws at configuration.
  HilWorld(drivers::Clock& clock, const model::VehicleParams& vehicle, const RuntimeConfig& config);

  drivers::I2cBus& i2c() { return i2c_; }
  drivers::CanBus& can_host() { return nodes_.host_port(); }
  drivers::SimActuatorNodes& nodes() { return nodes_; }
  drivers::I2cSimBus& i2c_sim() { return i2c_; }
  drivers::Ms5837Emulator& pressure_chip() { return ms_; }
  // Fault injection: the truth offsets, and an injector advance_to() runs (not owned; null: none).
  HilSensorOffsets& sensor_offsets() { return offsets_; }
  void set_fault_injector(FaultInjector* injector) { faults_ = injector; }

  // Steps the plant from its time to t_us (sensor clock base) with the mechanisms' true
  // positions, feeds the sensor emulators the new truth and runs the CAN nodes. Never throws.
  void advance_to(std::int64_t t_us);
  // A fix when surfaced, once per second (none under water).
  HilGpsFix gps(std::int64_t now_us);

  const model::Plant& plant() const { return plant_; }
  std::int64_t time_us() const { return t_us_; }
  model::StepStatus last_status() const { return status_; }

 private:
  void feed_sensors();

  drivers::Clock& clock_;
  model::Plant plant_;
  drivers::ImuMounting mounting_;
  drivers::I2cSimBus i2c_;
  drivers::Icm20948Emulator icm_;
  drivers::Ms5837Emulator ms_;
  drivers::SimActuatorNodes nodes_;
  double ballast_density_;
  double dt_;
  std::int64_t t_us_;
  std::int64_t t0_us_;
  std::int64_t next_gps_us_ = 0;
  double gps_sigma_;
  double gps_velocity_sigma_;
  std::mt19937_64 rng_;
  model::StepStatus status_ = model::StepStatus::kOk;
  HilSensorOffsets offsets_;
  FaultInjector* faults_ = nullptr;
};

}  // namespace glider::firmware
