#pragma once
// GpsSource over gpsd (libgps, Debian libgps-dev): a JSON watch on gpsd's socket, read without
// blocking. The constructor throws std::runtime_error with what to do when gpsd is not there
// (configuration time); poll() never throws and reports a dropped connection through connected().
#include <memory>
#include <string>

#include "drivers/clock.h"
#include "drivers/gps/gps_source.h"

namespace glider::drivers {

struct GpsdConfig {
  std::string host = "localhost";
  std::string port = "2947";  // gpsd's default
};

class GpsdSource final : public GpsSource {
 public:
  // Connects and starts the watch. Throws std::runtime_error when gpsd cannot be reached (or the
  // build has no libgps).
  GpsdSource(Clock& clock, GpsdConfig config = {});
  ~GpsdSource() override;
  GpsdSource(const GpsdSource&) = delete;
  GpsdSource& operator=(const GpsdSource&) = delete;

  bool poll(GpsFix& fix) override;
  bool connected() const override { return connected_; }
  static bool available();  // built with libgps

 private:
  struct Impl;
  Clock& clock_;
  GpsdConfig config_;
  std::unique_ptr<Impl> impl_;
  bool connected_ = false;
};

}  // namespace glider::drivers
