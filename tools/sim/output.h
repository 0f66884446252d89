#pragma once
// What glider-sim records: one row per output sample, written as CSV and as an LCM log
// (channel GLIDER_TRUTH, glider_msgs::vehicle_state_t) holding the same data.

#include <memory>
#include <ostream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "model/plant.h"

namespace lcm {
class LogFile;
}

namespace glider::sim {

// The CSV header, exactly: t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rp1,rp2,rp3,m_b,delta_r (SI units).
extern const char* const kCsvHeader;
inline constexpr const char* kTruthChannel = "GLIDER_TRUTH";

struct Sample {
  double t = 0.0;                                          // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m NED
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> NED
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();         // phi, theta, psi, rad
  Eigen::Vector3d v_rel = Eigen::Vector3d::Zero();         // (u, v, w) through the water, body, m/s
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();         // (p, q, r), rad/s
  Eigen::Vector3d r_p = Eigen::Vector3d::Zero();           // m
  double m_b = 0.0;                                        // kg
  double delta_r = 0.0;                                    // rad
  double speed = 0.0, alpha = 0.0, beta = 0.0;             // m/s, rad, rad
};

// The sample of the plant's present state at time t (velocity relative to the water current at the
// vehicle's depth).
Sample sample_of(double t, const model::Plant& plant);

void write_csv_header(std::ostream& out);
void write_csv_row(std::ostream& out, const Sample& s);

// Writes vehicle_state_t events to an LCM log file; event timestamps are the sample times.
class LcmLogWriter {
 public:
  // Throws std::runtime_error if the file cannot be opened for writing.
  explicit LcmLogWriter(const std::string& path);
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;
  void write(const Sample& s);
  // Flushes and checks the file to its end; throws std::runtime_error if any write failed.
  void close();

 private:
  std::unique_ptr<lcm::LogFile> log_;
  long long event_ = 0;
};

}  // namespace glider::sim
