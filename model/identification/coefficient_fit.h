#pragma once
// Least-squares identification of the eq. 21-22 coefficients (and the rudder terms of
// model/hydrodynamics.h) from CFD or tow-tank runs (paper section 4.2, Table 4). Each of the six
// flow-frame equations is linear in its coefficients and is fitted on its own:
//   D  = K_D0 V^2 + K_D alpha^2 V^2            SF = K_beta beta V^2 + K_SF_delta delta_r V^2
//   L  = K_L0 V^2 + K_alpha alpha V^2          T1 = K_MR beta V^2 + K_p p V^2
//   T2 = K_M0 V^2 + K_M alpha V^2 + K_q q V^2  T3 = K_MY beta V^2 + K_r r V^2 + K_N_delta delta_r V^2
// Standard errors: sigma_j = sqrt(s^2 [(A^T W A)^-1]_jj), s^2 = r^T W r / (n - p).
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/identification/runs_table.h"
#include "model/vehicle_params.h"

namespace glider::model::identification {

enum class Weighting {
  kUniform,   // ordinary least squares: every run's error has the same size
  kRelative,  // each load component of a run, in the file's frame, has an error proportional to
              // its size (floored at 1 % of the component's largest value), propagated to the flow
              // frame: CFD convergence tolerances and tow-tank balances are relative
};

struct FitOptions {
  Weighting weighting = Weighting::kRelative;
  // Coefficients taken as known (name -> value): their term is subtracted and they are not fitted.
  std::map<std::string, double> fixed;
  // Refuse a design whose column-normalised condition number exceeds this.
  double max_condition = 1e6;
  // The frame of the rate damping the coefficients are for (hydro.rate_damping_frame): with kFlow
  // body-frame runs are rotated whole, T = R_BW^T M_b; with kBody the damping is not rotated.
  RateDampingFrame rate_damping_frame = RateDampingFrame::kFlow;
};

struct CoefficientEstimate {
  std::string name;   // "K_D0", ... as in HydroCoefficients
  std::string unit;   // "kg/m", ...
  double value = 0.0;
  double sigma = 0.0;  // 1-sigma standard error (0 when fixed)
  bool fixed = false;
};

struct EquationFit {
  std::string quantity;  // "D", "SF", "L", "T1", "T2", "T3"
  std::string description;
  std::vector<CoefficientEstimate> coefficients;
  int n_runs = 0;              // runs fitted: those where some free regressor is non-zero
  int n_uninformative = 0;     // runs left out (every free regressor zero: the model says 0)
  double max_uninformative_load = 0.0;  // largest |load| among those, N or N m: a model check
  double rms_residual = 0.0;  // N or N m, unweighted
  double r_squared = 0.0;     // 1 - SS_res / SS_tot (about the mean)
  double condition = 0.0;     // of the column-normalised weighted design (1 when one column)
};

struct CoefficientFit {
  std::vector<EquationFit> equations;  // D, SF, L, T1, T2, T3
  HydroCoefficients coefficients;      // the estimates (and fixed values); other fields default
};

// The data cannot identify some coefficients. what() lists each with the reason; coefficients()
// names them.
class IdentifiabilityError : public std::invalid_argument {
 public:
  IdentifiabilityError(const std::string& what, std::vector<std::string> names)
      : std::invalid_argument(what), names_(std::move(names)) {}
  const std::vector<std::string>& coefficients() const { return names_; }

 private:
  std::vector<std::string> names_;
};

// Names of every coefficient fit_hydro_coefficients estimates, in equation order.
const std::vector<std::string>& hydro_coefficient_names();

// Fits every equation. Throws IdentifiabilityError (all problems at once) when a coefficient's
// variable never varies (e.g. beta in every run the same: K_beta, K_MR, K_MY), when an equation
// has no more runs than free coefficients, or when its design is rank-deficient or worse
// conditioned than options.max_condition; std::invalid_argument for an unknown --fix name.
CoefficientFit fit_hydro_coefficients(const RunsTable& table, const FitOptions& options = {});

}  // namespace glider::model::identification
