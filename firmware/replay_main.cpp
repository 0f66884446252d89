// glider-replay LOG: replays a flight log through the core and checks the outputs bit for bit.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "firmware/replay/replay.h"

int main(int argc, char** argv) {
  CLI::App app{"glider-replay: feed a flight log's tick inputs through the core, compare the outputs bit for bit"};
  std::string path;
  app.add_option("log", path, "flight log (.lcmlog) or run folder")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto files = glider::firmware::run_log_files(path);
    const auto r = glider::firmware::replay_logs(files);
    std::printf("glider-replay: %zu file(s), %lld ticks replayed: %lld identical, %lld different, %lld without logged outputs\n",
                files.size(), static_cast<long long>(r.ticks), static_cast<long long>(r.identical),
                static_cast<long long>(r.different), static_cast<long long>(r.unmatched));
    if (r.different > 0) {
      std::printf("glider-replay: first difference at tick %lld (%s)\n",
                  static_cast<long long>(r.first_difference_tick), r.first_difference.c_str());
      return 1;
    }
    return r.ticks > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "glider-replay: %s\n", e.what());
    return 2;
  }
}
