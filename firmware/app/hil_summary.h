#pragma once
// What a HIL run prints at its end and shows while it runs: yos flown, depth, the estimate's
// error against the plant's truth, the supervisor's events.
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/telemetry/tick_record.h"

namespace glider::firmware {

class HilSummary {
 public:
  void add(const TickRecord& r);
  std::string progress_line() const;
  std::string report() const;
  int yos() const { return yos_; }
  double max_depth() const { return max_depth_; }
  bool surfaced_at_end() const { return last_depth_ < 0.5; }
  double position_error_rms() const;
  double attitude_error_rms_deg() const;
  double depth_error_rms() const;
  const std::vector<std::string>& events() const { return events_; }

 private:
  double t0_ = -1.0, t_ = 0.0;
  int yos_ = 0;
  std::string mode_ = "idle";
  double max_depth_ = 0.0, last_depth_ = 0.0;
  double pos_sq_ = 0.0, att_sq_ = 0.0, depth_sq_ = 0.0, last_pos_err_ = 0.0;
  std::int64_t n_err_ = 0;
  double horizontal_ = 0.0;
  std::vector<std::string> events_;
  bool aborted_ = false;
  std::string abort_reason_;
};

}  // namespace glider::firmware
