#pragma once
// Identification of the flight-model parameters from a log: minimise the misfit between the
// modelled vertical velocity w (flight_model.h) and the one measured from the pressure record,
// over the fit part of the log (Merckelbach et al. 2019's calibration, by Levenberg-Marquardt),
// then validate on the rest: w against dP/dt and U against an independent speed (DVL) if logged.
#include <map>
#include <string>
#include <vector>

#include "model/identification/flight_log.h"
#include "model/identification/flight_model.h"

namespace glider::model::identification {

// Names accepted in FlightFitOptions::parameters (FlightParams members of the same name).
const std::vector<std::string>& fittable_parameters();

struct FlightFitOptions {
  std::vector<std::string> parameters{"C_D0", "V_g"};
  FlightModelKind model = FlightModelKind::kDynamic;
  double fit_min_depth_m = 5.0;   // samples shallower are left out of the fit (surface effects)
  double eval_min_depth_m = 3.0;  // validation uses every under-water sample deeper than this
  // Huber loss threshold in units of the residual scale (1.4826 MAD); <= 0: plain least squares.
  double huber_k = 1.5;
  // Weight of the speed-through-water misfit (U - speed_mps, where logged in the fit part)
  // against the w misfit; 0 fits on w only, as for a glider without a DVL.
  double speed_weight = 0.0;
  int max_iterations = 60;
  // Compare the model with w_meas through the same difference operator (as_measured), so that the
  // smoothing of the measured depth rate does not count as model error at the inflections.
  bool measurement_operator = true;
  // Candidate delays (s) of the pitch/ballast record against the pressure record; the fit is run
  // for each and the one with the least fit cost is kept (Slocum: science vs nav clock).
  std::vector<double> input_delays_s{0.0};
  // Shallower than this the dynamic model's glider floats at rest (its state is reset): 0.5 m for a
  // Slocum's pressure sensor; a SeaExplorer reads 1-1.5 m at the surface.
  double surface_depth_m = 0.5;
};

struct Stat {
  std::size_t n = 0;
  double rms = kNaN;   // m/s
  double bias = kNaN;  // m/s, mean of model - measured
};

struct FitReport {
  FlightParams params;
  std::map<std::string, double> standard_error;  // same unit as the parameter
  std::map<std::string, double> correlation_with_first;  // correlation with parameters[0]
  double input_delay_s = 0.0;  // the chosen one of FlightFitOptions::input_delays_s
  double fit_cost = kNaN;      // robust weighted sum of squared w residuals, m^2/s^2
  double inflation = 1.0;  // sqrt of the factor for serially correlated residuals in the errors
  int iterations = 0;
  bool converged = false;
  double split_time_s = kNaN;  // fit: time < split; validation: time >= split
  int fit_cycles = 0, validation_cycles = 0;
  Stat w_fit, w_validation, U_validation, U_fit;
  Stat w_validation_no_skill;  // constant |w| per direction, from the fit part (a no-skill model)
  FlightPrediction prediction;  // over the whole log, with the fitted parameters and delay
  std::vector<double> w_model;  // the modelled w as compared with w_meas (as_measured if chosen)
  std::vector<unsigned char> fit_mask, validation_mask;
};

// Split time at fraction f of the log's duration, moved forward to the next surface sample or top
// inflection (pitch turning nose down), so that no yo is cut; surfacing_only: to the next surface
// sample only (logs with several yos per surfacing). Throws std::runtime_error when
// fewer than 100 samples are left after it.
double split_time_at_fraction(const FlightSeries& s, const FlightDerived& d, double fraction,
                              bool surfacing_only = false);

// Fits options.parameters starting from `initial` on the samples before split_time_s and reports
// the validation statistics on those after it. Throws std::runtime_error on an unknown parameter
// name, too few fit samples or a singular fit (parameter not identified by the data).
FitReport fit_flight_model(const FlightSeries& s, const FlightDerived& d, const FlightParams& initial,
                           double split_time_s, const FlightFitOptions& options);

// Statistics of model - measured over the mask (NaN measured values skipped).
Stat misfit(const std::vector<double>& model, const std::vector<double>& measured,
            const std::vector<unsigned char>& mask);

}  // namespace glider::model::identification
