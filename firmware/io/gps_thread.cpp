#include "firmware/io/gps_thread.h"

#include <chrono>
#include <cstdio>
#include <exception>

namespace glider::firmware {

GpsThread::GpsThread(Opener open, double retry_interval_s, double poll_interval_s)
    : open_(std::move(open)), retry_s_(retry_interval_s), poll_s_(poll_interval_s) {}

GpsThread::~GpsThread() { stop(); }

void GpsThread::start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void GpsThread::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

bool GpsThread::poll(drivers::GpsFix& fix) {
  const Stamped s = mailbox_.read();
  if (s.n == taken_) return false;
  taken_ = s.n;
  fix = s.fix;
  return true;
}

void GpsThread::run() {
  using clock = std::chrono::steady_clock;
  std::unique_ptr<drivers::GpsSource> source;
  bool said = false;  // the outage was reported
  auto next_try = clock::now();
  while (!stop_.load(std::memory_order_relaxed)) {
    if (!source && clock::now() >= next_try) {
      attempts_.fetch_add(1, std::memory_order_relaxed);
      try {
        source = open_();
        if (said) std::fprintf(stderr, "gliderd: GPS: connected\n");
        said = false;
      } catch (const std::exception& e) {
        if (!said) std::fprintf(stderr, "gliderd: warning: GPS: %s: flying without fixes, retrying every %g s\n",
                                e.what(), retry_s_);
        said = true;
        next_try = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(retry_s_));
      }
    }
    if (source) {
      drivers::GpsFix fix;
      while (source->poll(fix)) mailbox_.write({++written_, fix});
      if (!source->connected()) {
        std::fprintf(stderr, "gliderd: warning: GPS: connection lost, retrying every %g s\n", retry_s_);
        said = true;
        source.reset();
        next_try = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(retry_s_));
      }
    }
    connected_.store(source != nullptr, std::memory_order_relaxed);
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s_));
  }
}

}  // namespace glider::firmware
