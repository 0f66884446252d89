#pragma once
// The model-aided error-state EKF (docs/estimator.md). Process model: model/'s glider dynamics
// driven by the measured actuators and the gyro (estimator/process_model.h). Measurements, each
// fused at its own sample time: specific force, magnetic heading, depth from pressure, GPS
// position and velocity. The filter runs config.fusion_horizon behind the tick so that samples
// that arrive late are still fused in time order (PX4 EKF2's delayed-fusion horizon); the
// published estimate is brought up to the tick time by an output prediction over the buffered
// gyro samples. Samples older than the horizon are dropped and counted, never fused as new.
//
// step() never throws and never allocates; the same inputs in the same order give bit-identical
// outputs.
#include <array>
#include <cstdint>

#include "estimator/estimator.h"
#include "estimator/estimator_config.h"
#include "estimator/nav_state.h"
#include "estimator/process_model.h"
#include "model/vehicle_params.h"

namespace glider::estimator {

class Ekf {
 public:
  // Throws std::invalid_argument on a bad config (EstimatorConfig::validate) or vehicle.
  Ekf(const model::VehicleParams& vehicle, const EstimatorConfig& config);
  // The kinematic process (config.process_model == kKinematic, docs/estimator.md "Real data:
  // comet"): no vehicle model; driven by attitude and through-water velocity measurements.
  explicit Ekf(const EstimatorConfig& config);

  void step(const EstimatorInput& in);
  const Estimate& estimate() const { return est_; }
  const EstimatorHealth& health() const { return health_; }
  void reset();

  // The filter's own (delayed) state, for tests and NEES.
  const NavState& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  std::int64_t filter_utime() const { return t_; }
  const EstimatorConfig& config() const { return cfg_; }
  static constexpr int kStates = kN;

 private:
  struct ActuatorSnapshot {
    double r_p1 = 0.0, r_p1_dot = 0.0, m_b = 0.0, delta_r = 0.0;
    bool moving = false;  // r_p1 or m_b changed since the previous status
  };
  template <typename T, int Cap>
  struct Ring {
    std::array<T, Cap> items{};
    int head = 0, size = 0;
    bool push(const T& v) {
      if (size == Cap) return false;
      items[static_cast<std::size_t>((head + size) % Cap)] = v;
      ++size;
      return true;
    }
    const T& front() const { return items[static_cast<std::size_t>(head)]; }
    const T& at(int i) const { return items[static_cast<std::size_t>((head + i) % Cap)]; }
    void pop() {
      head = (head + 1) % Cap;
      --size;
    }
    void clear() { head = size = 0; }
  };
  struct ImuEntry {
    ImuMeasurement m;
    ActuatorSnapshot a;
  };
  struct PressureEntry {
    PressureMeasurement m;
    ActuatorSnapshot a;
  };
  struct GpsEntry {
    GpsMeasurement m;
    ActuatorSnapshot a;
  };
  struct AttitudeEntry {
    AttitudeMeasurement m;
  };
  struct WaterVelocityEntry {
    WaterVelocityMeasurement m;
  };
  // Fault declaration of one sensor: frozen (bit-identical samples), failing its gate, stopped.
  struct Monitor {
    std::array<double, 3> last{};
    bool have_last = false;
    int repeats = 0;
    int changes = 0;
    bool frozen = false;
    int gate_failures = 0;
    int gate_passes = 0;
    bool gate_fault = false;
    bool stopped = false;
    std::int64_t last_utime = 0;
    double nis_avg = 0.0;
    std::int64_t nis_utime = 0;
    std::int64_t gate_fault_since = 0;
    bool faulty() const { return frozen || gate_fault || stopped; }
  };
  static constexpr int kSensors = static_cast<int>(EstimatorSensor::kCount);

  void ingest(const EstimatorInput& in);
  // A sample is taken unless invalid or older than the filter's time (each counted).
  bool admit(bool valid, std::int64_t utime);
  // Buffered for fusion once initialised; a full ring counts the sample lost.
  template <typename RingT, typename Entry>
  void keep(RingT& ring, const Entry& e) {
    if (initialised_ && !ring.push(e)) ++health_.buffer_overflows;
  }
  void check_frozen(Monitor& m, const Eigen::Vector3d& v);
  void try_initialise();
  void process_events(std::int64_t t_fusion);
  void clear_buffers();  // the delayed-fusion buffers, all five
  void propagate_to(std::int64_t t_us);
  void fuse_imu(const ImuEntry& e);
  void fuse_pressure(const PressureEntry& e);
  void fuse_gps(const GpsEntry& e);
  void fuse_attitude(const AttitudeEntry& e);
  void fuse_water_velocity(const WaterVelocityEntry& e);
  void init_covariances();
  // Zero through-water velocity while floating at rest (EstimatorInput::floating_at_rest).
  void fuse_rest();
  // A GPS fix inside a span of EstimatorInput::floating_at_rest, on the surface.
  bool at_rest(std::int64_t utime) const;
  // Gate, test ratio, NIS, fault bookkeeping, then sequential scalar Joseph updates.
  template <int M>
  bool fuse(EstimatorSensor s, const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, kN>& H,
            const Eigen::Matrix<double, M, 1>& r, double gate, int failures_for_fault, std::int64_t utime);
  void clamp_covariance();
  void publish(std::int64_t t_us);
  ProcessInput input(const ActuatorSnapshot& a) const;
  Monitor& mon(EstimatorSensor s) { return monitors_[static_cast<std::size_t>(s)]; }

  EstimatorConfig cfg_;
  GliderProcess process_;
  std::array<double, kN> var_max_{};

  bool initialised_ = false;
  NavState x_;
  Covariance P_ = Covariance::Identity();
  std::int64_t t_ = 0;
  std::int64_t diverged_since_ = -1;  // utime the filter went wrong (Ekf::step), -1: it is not
  bool nav_at_clamp_ = false;         // this step: an attitude or velocity variance at its clamp
  Eigen::Vector3d gyro_held_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_held_ = Eigen::Vector3d::Zero();  // the last specific force (the stall's inertial input)
  bool accel_held_valid_ = false;
  DynamicsJacobian J_;
  bool J_valid_ = false;
  bool J_inertial_ = false;  // J_ is of the inertial stall mode
  // Filter time the filter's own velocity entered the stall under the surface layer (-1: not in
  // it); the inertial mode flies at most EstimatorConfig::inertial_max_time from there.
  std::int64_t stall_since_ = -1;

  Ring<ImuEntry, 64> imu_;
  Ring<PressureEntry, 32> pressure_;
  Ring<GpsEntry, 16> gps_;
  Ring<AttitudeEntry, 32> attitude_;
  Ring<WaterVelocityEntry, 32> water_velocity_;
  std::array<Monitor, kSensors> monitors_{};

  ActuatorSnapshot act_;       // newest measured
  ActuatorSnapshot act_held_;  // as of the filter's time
  std::int64_t last_motion_utime_ = 0;  // filter time the actuators last moved
  std::int64_t act_utime_ = 0;
  bool have_act_ = false;
  // The newest span of EstimatorInput::floating_at_rest, by tick time: [rest_from_, rest_to_]
  // (rest_to_ = -1 while it holds).
  bool resting_ = false;
  std::int64_t rest_from_ = -1, rest_to_ = -1;
  // For the initialisation: newest samples seen.
  bool have_imu_ = false, have_mag_ = false, have_pressure_ = false, have_gps_ = false, have_attitude_ = false;
  AttitudeMeasurement first_attitude_;
  ImuMeasurement first_imu_;
  Eigen::Vector3d first_mag_ = Eigen::Vector3d::Zero();
  PressureMeasurement first_pressure_;
  GpsMeasurement first_gps_;

  Estimate est_;
  EstimatorHealth health_;
};

}  // namespace glider::estimator
