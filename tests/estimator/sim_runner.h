#pragma once
// Flies a sawtooth (flight_harness.h) with a sensor source, runs the Ekf on it and measures what
// the issue asks for: attitude and depth RMS, the horizontal error at each surfacing against the
// distance run under water, for the filter and for a constant-speed attitude-only dead reckoning
// (what a Slocum does on board), the current error, and NEES against the truth.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "estimator/ekf.h"
#include "tests/estimator/flight_harness.h"

namespace glider::estimator::testing {

struct Surfacing {
  double distance = 0.0;   // m over ground since the dive started
  double ekf_error = 0.0;  // m, horizontal, before the first GPS fix
  double dr_error = 0.0;   // m, the dead reckoning's
  double time = 0.0;       // s
};

struct RunMetrics {
  double attitude_rms = 0.0;  // rad (rotation angle)
  double depth_rms = 0.0;     // m
  std::vector<Surfacing> surfacings;
  double current_error = 0.0;  // m/s, |c_est - c_true| at the end (after the last surfacing's fixes)
  double current_error_after_two = -1.0;  // m/s, 30 s into the 2nd surfacing's fixes
  double nees_sum = 0.0;       // sum over samples of e' P^-1 e (18 dof)
  int nees_samples = 0;
  std::vector<double> nees;    // per sample (one per 10 s)
  // Per state: sum over the NEES samples of e_i^2 / P_ii (1 dof each; mean 1 when consistent).
  Eigen::Matrix<double, kN, 1> nees_state = Eigen::Matrix<double, kN, 1>::Zero();
  bool always_healthy_after_init = true;
  std::uint32_t fault_bits_seen = 0;
  std::uint32_t late = 0;
  double inertial_time = 0.0;  // s flown on the accelerometer in the stall (EstimatorHealth)
  double sim_time = 0.0;
};

// Sensors: any class with bool tick(SawtoothFlight&, EstimatorInput&) and gyro_bias(), accel_bias().
template <typename Sensors>
RunMetrics run_sawtooth(Ekf& ekf, SawtoothFlight& f, Sensors& sensors, double warmup = 20.0) {
  RunMetrics m;
  EstimatorInput in;
  double att2 = 0.0, dep2 = 0.0;
  long n = 0;
  Phase last_phase = f.phase();
  Eigen::Vector2d dr = Eigen::Vector2d::Zero(), last_true = f.position().head<2>();
  double dist = 0.0;
  double next_nees = warmup;
  double surface_since = -1.0;
  const double trace = std::getenv("GLIDER_TRACE") ? std::atof(std::getenv("GLIDER_TRACE")) : 0.0;  // s
  double next_trace = 0.0;
  while (sensors.tick(f, in)) {
    ekf.step(in);
    const Estimate& e = ekf.estimate();
    const double t = f.time();
    const model::State& s = f.plant().state();
    const Eigen::Vector2d p_true = f.position().head<2>();
    if (f.phase() == Phase::kDive || f.phase() == Phase::kClimb) dist += (p_true - last_true).norm();
    last_true = p_true;

    if (e.initialised && t > warmup) {
      const double a = attitude_error(e.attitude, s.attitude);
      att2 += a * a;
      dep2 += (e.position_ned.z() - s.position.z()) * (e.position_ned.z() - s.position.z());
      ++n;
      if (!ekf.health().healthy && m.always_healthy_after_init) {
        m.always_healthy_after_init = false;
        const EstimatorHealth& h = ekf.health();
        std::printf("first unhealthy at %.1f s: cov %d nis_high %d faults 0x%x nis %.2f %.2f %.2f %.2f %.2f\n", t,
                    h.covariance_bound_exceeded, h.nis_high, h.fault_bits, h.nis[0], h.nis[1], h.nis[2], h.nis[3],
                    h.nis[4]);
      }
      m.fault_bits_seen |= ekf.health().fault_bits;
    }
    // Dead reckoning: reset at the dive start to the filter's (GPS-fixed) position; then the
    // constant glide speed along the estimated pitch and heading, no current.
    if (f.phase() == Phase::kDive && last_phase == Phase::kSurface) {
      dr = e.position_ned.head<2>();
      dist = 0.0;
    }
    if (f.phase() == Phase::kDive || f.phase() == Phase::kClimb) {
      const double V = f.phase() == Phase::kDive ? f.dive().V : f.climb().V;
      const double alpha = f.phase() == Phase::kDive ? f.dive().alpha : f.climb().alpha;
      const double vh = V * std::cos(e.euler.y() - alpha);
      dr += 0.02 * vh * Eigen::Vector2d(std::cos(e.euler.z()), std::sin(e.euler.z()));
    }
    if (f.phase() == Phase::kSurface && last_phase == Phase::kClimb) {
      Surfacing su;
      su.distance = dist;
      su.ekf_error = (e.position_ned.head<2>() - p_true).norm();
      su.dr_error = (dr - p_true).norm();
      su.time = t;
      m.surfacings.push_back(su);
      surface_since = t;
    }
    if (m.surfacings.size() == 2 && surface_since > 0.0 && t > surface_since + 45.0 && m.current_error_after_two < 0) {
      m.current_error_after_two = (e.current_ne - f.current_ne()).norm();
    }
    last_phase = f.phase();
    if (trace && e.initialised && t >= next_trace) {
      next_trace += trace;
      const NavState tr = f.truth_nav();
      NavState xt = tr;
      sensors.truth().at(ekf.filter_utime(), xt);  // biases as of the filter's time
      const Covariance& P = ekf.covariance();
      const Eigen::Vector3d eth = quat_log(e.attitude.conjugate() * s.attitude);
      std::printf("T %.0f ph %d z %.2f c %.4f %.4f (sd %.4f %.4f) true %.4f %.4f v %.3f %.3f %.3f true %.3f %.3f %.3f "
                  "pe %.2f %.2f mb %.3f sd %.3f th %.3f %.3f %.3f deg sd %.3f %.3f %.3f faults 0x%x dbg %.5f %.5f %.5f dba %.4f %.4f %.4f\n",
                  t, static_cast<int>(f.phase()), s.position.z(), e.current_ne.x(), e.current_ne.y(), std::sqrt(P(15, 15)),
                  std::sqrt(P(16, 16)), tr.c.x(), tr.c.y(), e.velocity_body.x(), e.velocity_body.y(), e.velocity_body.z(),
                  tr.v.x(), tr.v.y(), tr.v.z(), e.position_ned.x() - tr.p.x(), e.position_ned.y() - tr.p.y(),
                  e.buoyancy_offset, std::sqrt(P(17, 17)), eth.x() / kDeg, eth.y() / kDeg, eth.z() / kDeg,
                  std::sqrt(P(3, 3)) / kDeg, std::sqrt(P(4, 4)) / kDeg, std::sqrt(P(5, 5)) / kDeg, ekf.health().fault_bits,
                  ekf.state().bg.x() - xt.bg.x(), ekf.state().bg.y() - xt.bg.y(), ekf.state().bg.z() - xt.bg.z(),
                  ekf.state().ba.x() - xt.ba.x(), ekf.state().ba.y() - xt.ba.y(), ekf.state().ba.z() - xt.ba.z());
    }
    // NEES every 10 s at the filter's own time.
    if (e.initialised && t > next_nees) {
      next_nees += 10.0;
      NavState x;
      if (sensors.truth().at(ekf.filter_utime(), x)) {
        const ErrorVector err = difference(x, ekf.state());
        const double q = err.dot(ekf.covariance().ldlt().solve(err));
        m.nees.push_back(q);
        for (int i = 0; i < kN; ++i) m.nees_state(i) += err(i) * err(i) / ekf.covariance()(i, i);
        m.nees_sum += q;
        ++m.nees_samples;
      }
    }
  }
  m.attitude_rms = n > 0 ? std::sqrt(att2 / static_cast<double>(n)) : 0.0;
  m.depth_rms = n > 0 ? std::sqrt(dep2 / static_cast<double>(n)) : 0.0;
  m.current_error = (ekf.estimate().current_ne - f.current_ne()).norm();
  m.late = ekf.health().late_samples;
  m.inertial_time = ekf.health().inertial_time;
  m.sim_time = f.time();
  return m;
}

inline void print_metrics(const char* name, const RunMetrics& m) {
  std::printf("%s: %.0f s, attitude RMS %.3f deg, depth RMS %.4f m, current error %.4f m/s (after 2: %.4f), "
              "NEES mean %.2f (18 dof, %d samples), faults seen 0x%x, healthy %d, inertial %.1f s\n",
              name, m.sim_time, m.attitude_rms / kDeg, m.depth_rms, m.current_error, m.current_error_after_two,
              m.nees_samples ? m.nees_sum / m.nees_samples : 0.0, m.nees_samples, m.fault_bits_seen,
              m.always_healthy_after_init, m.inertial_time);
  if (m.nees_samples > 0) {
    std::printf("  per-state e^2/P:");
    for (int i = 0; i < kN; ++i) std::printf(" %.3f", m.nees_state(i) / m.nees_samples);
    std::printf("\n");
  }
  for (const Surfacing& s : m.surfacings)
    std::printf("  surfacing at %.0f s: run %.1f m, EKF %.2f m (%.2f %%), DR %.2f m (%.2f %%), ratio DR/EKF %.1f\n",
                s.time, s.distance, s.ekf_error, 100.0 * s.ekf_error / s.distance, s.dr_error,
                100.0 * s.dr_error / s.distance, s.dr_error / std::max(s.ekf_error, 1e-9));
}

}  // namespace glider::estimator::testing
