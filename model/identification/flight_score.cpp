#include "model/identification/flight_score.h"

#include <algorithm>
#include <cmath>

namespace glider::model::identification {

std::vector<unsigned char> depth_window_mask(const FlightDerived& d, const std::vector<unsigned char>& base,
                                             const ScoreRules& rules) {
  const std::size_t n = d.depth_m.size();
  std::vector<unsigned char> m(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!base.empty() && !base[i]) continue;
    if (d.cycle[i] < 0 || !std::isfinite(d.w_meas[i])) continue;
    if (d.depth_m[i] >= rules.min_depth_m && d.depth_m[i] <= rules.max_depth_m) m[i] = 1;
  }
  return m;
}

std::vector<unsigned char> dvl_quality_mask(const FlightSeries& s, const std::vector<unsigned char>& mask,
                                            const ScoreRules& rules) {
  const std::size_t n = s.size();
  std::vector<unsigned char> m(n, 0);
  const bool spikes = rules.dvl_median_window_s > 0.0 && std::isfinite(rules.dvl_max_median_dev_mps);
  std::size_t lo = 0, hi = 0;
  std::vector<double> win;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = s.speed_mps[i];
    if (!mask[i] || !std::isfinite(u) || u < rules.dvl_min_speed_mps || u > rules.dvl_max_speed_mps) continue;
    if (spikes) {
      while (s.time_s[lo] < s.time_s[i] - rules.dvl_median_window_s) ++lo;
      while (hi < n && s.time_s[hi] <= s.time_s[i] + rules.dvl_median_window_s) ++hi;
      win.clear();
      for (std::size_t j = lo; j < hi; ++j)
        if (std::isfinite(s.speed_mps[j])) win.push_back(s.speed_mps[j]);
      std::nth_element(win.begin(), win.begin() + static_cast<long>(win.size() / 2), win.end());
      if (std::abs(u - win[win.size() / 2]) > rules.dvl_max_median_dev_mps) continue;
    }
    m[i] = 1;
  }
  return m;
}

Scores score(const FlightSeries& s, const FlightDerived& d, const std::vector<double>& w_model,
             const std::vector<double>& U_model, const std::vector<unsigned char>& base, const ScoreRules& rules) {
  Scores sc;
  sc.w_mask = depth_window_mask(d, base, rules);
  sc.dvl_mask = dvl_quality_mask(s, sc.w_mask, rules);
  const std::size_t n = s.size();
  std::vector<unsigned char> dive(n, 0), climb(n, 0), udive(n, 0), uclimb(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool down = s.pitch_rad[i] < 0.0;
    dive[i] = sc.w_mask[i] && down;
    climb[i] = sc.w_mask[i] && !down;
    udive[i] = sc.dvl_mask[i] && down;
    uclimb[i] = sc.dvl_mask[i] && !down;
  }
  sc.w = misfit(w_model, d.w_meas, sc.w_mask);
  sc.w_dives = misfit(w_model, d.w_meas, dive);
  sc.w_climbs = misfit(w_model, d.w_meas, climb);
  sc.U = misfit(U_model, s.speed_mps, sc.dvl_mask);
  sc.U_dives = misfit(U_model, s.speed_mps, udive);
  sc.U_climbs = misfit(U_model, s.speed_mps, uclimb);
  return sc;
}

Application apply_flight_model(const FlightSeries& s, const FlightDerived& d, const FlightParams& params,
                               FlightModelKind kind, double input_delay_s, bool measurement_operator,
                               const ScoreRules& rules, double surface_depth_m) {
  Application a;
  a.prediction = predict(params, delayed_inputs(s, input_delay_s), kind, surface_depth_m);
  a.w_model = measurement_operator ? as_measured(s, d, a.prediction.w) : a.prediction.w;
  a.scores = score(s, d, a.w_model, a.prediction.U, {}, rules);
  return a;
}

}  // namespace glider::model::identification
