#include "output.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "glider_msgs/vehicle_state_t.hpp"
#include "model/hydrodynamics.h"

namespace glider::sim {

const char* const kCsvHeader = "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rp1,rp2,rp3,m_b,delta_r";

Sample sample_of(double t, const model::Plant& plant) {
  const model::State& st = plant.state();
  Sample s;
  s.t = t;
  s.position = st.position;
  s.attitude = st.attitude;
  s.euler = model::euler_from_quaternion(st.attitude);
  const Eigen::Vector3d current = plant.environment().current(st.position.z());
  s.v_rel = st.v - st.attitude.conjugate() * current;
  s.omega = st.omega;
  s.r_p = st.r_p;
  s.m_b = st.m_b;
  s.delta_r = st.delta_r;
  const model::FlowAngles fa = model::flow_angles(s.v_rel);
  s.speed = fa.V;
  s.alpha = fa.alpha;
  s.beta = fa.beta;
  return s;
}

void write_csv_header(std::ostream& out) { out << kCsvHeader << '\n'; }

void write_csv_row(std::ostream& out, const Sample& s) {
  // %.9g keeps sub-millimetre positions over kilometres and micro-radians.
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t,
                s.position.x(), s.position.y(), s.position.z(), s.euler(0), s.euler(1), s.euler(2), s.v_rel.x(),
                s.v_rel.y(), s.v_rel.z(), s.omega.x(), s.omega.y(), s.omega.z(), s.r_p.x(), s.r_p.y(), s.r_p.z(),
                s.m_b, s.delta_r);
  out << buf;
}

LcmLogWriter::LcmLogWriter(const std::string& path) : log_(std::make_unique<lcm::LogFile>(path, "w")) {
  if (!log_->good()) throw std::runtime_error("cannot open LCM log '" + path + "' for writing");
}

LcmLogWriter::~LcmLogWriter() = default;

void LcmLogWriter::close() {
  FILE* f = log_->getFilePtr();
  if (f == nullptr || std::fflush(f) != 0 || std::ferror(f) != 0)
    throw std::runtime_error("writing the LCM log failed (disk full?)");
}

void LcmLogWriter::write(const Sample& s) {
  glider_msgs::vehicle_state_t m;
  m.utime = static_cast<int64_t>(std::llround(s.t * 1e6));
  for (int i = 0; i < 3; ++i) {
    m.position_ned[i] = s.position(i);
    m.euler[i] = s.euler(i);
    m.velocity_body[i] = s.v_rel(i);
    m.omega_body[i] = s.omega(i);
    m.r_p[i] = s.r_p(i);
  }
  m.quaternion[0] = s.attitude.w();
  m.quaternion[1] = s.attitude.x();
  m.quaternion[2] = s.attitude.y();
  m.quaternion[3] = s.attitude.z();
  m.m_b = s.m_b;
  m.delta_r = s.delta_r;
  m.speed = s.speed;
  m.alpha = s.alpha;
  m.beta = s.beta;
  std::vector<unsigned char> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev;
  ev.eventnum = event_++;
  ev.timestamp = m.utime;
  ev.channel = kTruthChannel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  if (log_->writeEvent(&ev) != 0) throw std::runtime_error("writing the LCM log failed");
}

}  // namespace glider::sim
