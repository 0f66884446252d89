#pragma once
// Scoring a flight model on a log the way the field does (Merckelbach et al. 2019 and the
// gliderflight examples): w against the measured depth rate in a mid-water depth window only
// (away from the surface and the inflections near the bottom of the yo), and speed through water
// only against DVL samples that pass a quality rule. Used both after a fit (validation part) and
// when a fitted model is applied to a new log (glider-ident flight --params).
#include <limits>
#include <vector>

#include "model/identification/flight_fit.h"
#include "model/identification/flight_log.h"
#include "model/identification/flight_model.h"

namespace glider::model::identification {

struct ScoreRules {
  double min_depth_m = 3.0;                                        // score deeper than this
  double max_depth_m = std::numeric_limits<double>::infinity();    // and not deeper than this
  // DVL quality rule: a logged speed is scored only inside [dvl_min_speed, dvl_max_speed] (spikes
  // and the zero the DVL reports without bottom or water lock are outside) ...
  double dvl_min_speed_mps = 0.0;
  double dvl_max_speed_mps = std::numeric_limits<double>::infinity();
  // ... and, when > 0, only where it differs from the median of the speeds within
  // +-dvl_median_window_s by no more than dvl_max_median_dev_mps (spike rejection).
  double dvl_median_window_s = 0.0;
  double dvl_max_median_dev_mps = std::numeric_limits<double>::infinity();
};

// Samples under water (d.cycle >= 0) with a measured w, in base (if not empty), with the depth in
// [min_depth_m, max_depth_m].
std::vector<unsigned char> depth_window_mask(const FlightDerived& d, const std::vector<unsigned char>& base,
                                             const ScoreRules& rules);
// Of `mask`, the samples whose logged speed through water passes the DVL quality rule.
std::vector<unsigned char> dvl_quality_mask(const FlightSeries& s, const std::vector<unsigned char>& mask,
                                            const ScoreRules& rules);

struct Scores {
  std::vector<unsigned char> w_mask, dvl_mask;  // what was scored
  Stat w, w_dives, w_climbs;  // dives: pitch < 0 (nose down); climbs: pitch > 0
  Stat U, U_dives, U_climbs;
};
// model - measured over the masks: w_model against d.w_meas, U_model against s.speed_mps.
Scores score(const FlightSeries& s, const FlightDerived& d, const std::vector<double>& w_model,
             const std::vector<double>& U_model, const std::vector<unsigned char>& base, const ScoreRules& rules);

// A fitted model applied to a log, predicting only: the prediction with the inputs delayed by
// input_delay_s (as the fit chose it), the modelled w as compared with w_meas (through the
// measurement operator when measurement_operator) and the scores.
struct Application {
  FlightPrediction prediction;
  std::vector<double> w_model;
  Scores scores;
};
Application apply_flight_model(const FlightSeries& s, const FlightDerived& d, const FlightParams& params,
                               FlightModelKind kind, double input_delay_s, bool measurement_operator,
                               const ScoreRules& rules, double surface_depth_m = 0.5);

}  // namespace glider::model::identification
