#include "firmware/app/hil_summary.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace glider::firmware {

void HilSummary::add(const TickRecord& r) {
  t_ = static_cast<double>(r.in.utime) * 1e-6;
  if (t0_ < 0.0) t0_ = t_;
  yos_ = r.out.control.mission.yo;
  mode_ = mission_mode_name(r.out.control.mission.mode);
  for (int i = 0; i < r.out.control.n_events; ++i) {
    const auto& e = r.out.control.events[static_cast<std::size_t>(i)];
    char line[200];
    std::snprintf(line, sizeof line, "t=%8.1f s  %-22s %s%s", static_cast<double>(e.utime) * 1e-6 - t0_,
                  controller::to_string(e.condition), e.tripped ? "tripped" : "cleared",
                  e.aborting ? (e.uses_pump && e.uses_moving_mass ? " -> ABORT (pump + moving mass)"
                                : e.uses_pump ? " -> ABORT (pump only)"
                                              : " -> ABORT (moving mass only)")
                             : "");
    events_.emplace_back(line);
  }
  aborted_ = r.out.control.aborted;
  if (aborted_) abort_reason_ = controller::to_string(r.out.control.abort_reason);
  if (!r.has_truth) return;
  const model::State& x = r.truth;
  last_depth_ = x.position.z();
  max_depth_ = std::max(max_depth_, x.position.z());
  horizontal_ = x.position.head<2>().norm();
  const auto& e = r.out.estimate;
  if (!e.initialised) return;
  last_pos_err_ = (e.position_ned - x.position).norm();
  pos_sq_ += last_pos_err_ * last_pos_err_;
  const double d = e.position_ned.z() - x.position.z();
  depth_sq_ += d * d;
  const double att = e.attitude.angularDistance(x.attitude) * 180.0 / M_PI;
  att_sq_ += att * att;
  ++n_err_;
}

double HilSummary::position_error_rms() const { return n_err_ ? std::sqrt(pos_sq_ / n_err_) : NAN; }
double HilSummary::attitude_error_rms_deg() const { return n_err_ ? std::sqrt(att_sq_ / n_err_) : NAN; }
double HilSummary::depth_error_rms() const { return n_err_ ? std::sqrt(depth_sq_ / n_err_) : NAN; }

std::string HilSummary::progress_line() const {
  char line[200];
  std::snprintf(line, sizeof line, "t %7.0f s | %-8s | yo %2d | depth %6.1f m | %6.0f m from start | est err %5.2f m",
                t_ - t0_, mode_.c_str(), yos_, last_depth_, horizontal_, last_pos_err_);
  return line;
}

std::string HilSummary::report() const {
  std::ostringstream s;
  char buf[256];
  s << "HIL run summary\n";
  std::snprintf(buf, sizeof buf, "  simulated time      %.1f s\n", t_ - t0_);
  s << buf;
  std::snprintf(buf, sizeof buf, "  yos flown           %d\n", yos_);
  s << buf;
  std::snprintf(buf, sizeof buf, "  max depth           %.2f m\n", max_depth_);
  s << buf;
  std::snprintf(buf, sizeof buf, "  end                 %s, depth %.2f m, %.0f m from the start\n",
                aborted_ ? ("aborted (" + abort_reason_ + ")").c_str() : mode_.c_str(), last_depth_, horizontal_);
  s << buf;
  std::snprintf(buf, sizeof buf,
                "  estimate vs truth   position %.2f m RMS, depth %.3f m RMS, attitude %.2f deg RMS\n",
                position_error_rms(), depth_error_rms(), attitude_error_rms_deg());
  s << buf;
  s << "  supervisor events   " << events_.size() << (events_.empty() ? " (none)\n" : "\n");
  for (const auto& e : events_) s << "    " << e << "\n";
  return s.str();
}

}  // namespace glider::firmware
