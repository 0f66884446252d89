#include "model/identification/coefficient_fit.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "model/hydrodynamics.h"

namespace glider::model::identification {

namespace {

// One regressor of an equation: coefficient name, unit, the variable it multiplies (nullptr for
// the constant term), and where the estimate goes.
struct Term {
  const char* name;
  const char* unit;
  const char* variable;  // for messages: "beta", "alpha^2", ...; nullptr: constant (times V^2)
  std::function<double(const Run&)> x;  // regressor without the V^2 factor
  double HydroCoefficients::*field;
};

struct Equation {
  const char* quantity;
  const char* description;
  double FlowFrameMeasurement::*y;
  std::vector<Term> terms;
};

const std::vector<Equation>& equations() {
  static const std::vector<Equation> eqs = [] {
    using HC = HydroCoefficients;
    const auto one = [](const Run&) { return 1.0; };
    return std::vector<Equation>{
        {"D", "drag (eq. 21)", &FlowFrameMeasurement::D,
         {{"K_D0", "kg/m", nullptr, one, &HC::K_D0},
          {"K_D", "kg/m/rad^2", "alpha^2", [](const Run& r) { return r.alpha * r.alpha; }, &HC::K_D}}},
        {"SF", "side force (eq. 21 + rudder)", &FlowFrameMeasurement::SF,
         {{"K_beta", "kg/m/rad", "beta", [](const Run& r) { return r.beta; }, &HC::K_beta},
          {"K_SF_delta", "kg/m/rad", "delta_r", [](const Run& r) { return r.delta_r; }, &HC::K_SF_delta}}},
        {"L", "lift (eq. 21)", &FlowFrameMeasurement::L,
         {{"K_L0", "kg/m", nullptr, one, &HC::K_L0},
          {"K_alpha", "kg/m/rad", "alpha", [](const Run& r) { return r.alpha; }, &HC::K_alpha}}},
        {"T1", "roll moment (eq. 22)", &FlowFrameMeasurement::T1,
         {{"K_MR", "kg/rad", "beta", [](const Run& r) { return r.beta; }, &HC::K_MR},
          {"K_p", "kg s/rad", "p", [](const Run& r) { return r.p; }, &HC::K_p}}},
        {"T2", "pitch moment (eq. 22)", &FlowFrameMeasurement::T2,
         {{"K_M0", "kg", nullptr, one, &HC::K_M0},
          {"K_M", "kg/rad", "alpha", [](const Run& r) { return r.alpha; }, &HC::K_M},
          {"K_q", "kg s/rad", "q", [](const Run& r) { return r.q; }, &HC::K_q}}},
        {"T3", "yaw moment (eq. 22 + rudder)", &FlowFrameMeasurement::T3,
         {{"K_MY", "kg/rad", "beta", [](const Run& r) { return r.beta; }, &HC::K_MY},
          {"K_r", "kg s/rad", "r", [](const Run& r) { return r.r; }, &HC::K_r},
          {"K_N_delta", "kg/rad", "delta_r", [](const Run& r) { return r.delta_r; }, &HC::K_N_delta}}},
    };
  }();
  return eqs;
}

std::string fmt_g(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// One pass over the six equations with the given flow-frame measurements.
void fit_equations(const std::vector<Run>& runs, const std::vector<FlowFrameMeasurement>& meas,
                   const std::vector<FlowFrameMeasurement>& sigma, const FitOptions& options, CoefficientFit& fit,
                   std::vector<std::string>& problems, std::vector<std::string>& refused) {
  const int n = static_cast<int>(runs.size());
  for (const auto& eq : equations()) {
    EquationFit ef;
    ef.quantity = eq.quantity;
    ef.description = eq.description;
    // Free terms; fixed terms go to the left-hand side.
    std::vector<const Term*> free;
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y(i) = meas[static_cast<std::size_t>(i)].*eq.y;
    for (const auto& t : eq.terms) {
      const auto it = options.fixed.find(t.name);
      if (it == options.fixed.end()) {
        free.push_back(&t);
        continue;
      }
      for (int i = 0; i < n; ++i) {
        const Run& r = runs[static_cast<std::size_t>(i)];
        y(i) -= it->second * t.x(r) * r.V * r.V;
      }
      fit.coefficients.*t.field = it->second;
    }
    // Identifiability, one reason per coefficient.
    bool ok = true;
    for (const Term* t : free) {
      if (!t->variable) continue;
      double lo = 1e300, hi = -1e300;
      for (const auto& r : runs) {
        lo = std::min(lo, t->x(r));
        hi = std::max(hi, t->x(r));
      }
      if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
        const std::string var = t->variable;
        problems.push_back(std::string(t->name) + ": " + var + " is " + fmt_g(lo) + " in every run (" +
                           eq.quantity + " equation), so its effect cannot be measured; add runs that vary " +
                           var + " or --fix " + t->name + "=VALUE");
        refused.emplace_back(t->name);
        ok = false;
      }
    }
    const int p = static_cast<int>(free.size());
    // Runs in which every free regressor of this equation is zero say nothing about its
    // coefficients (e.g. the side force of a pure alpha sweep); they are left out of the fit, so
    // that their (possibly exact) zero loads do not shrink the residual variance. Their largest
    // load is kept as a check of the model's zero there.
    std::vector<int> rows;
    for (int i = 0; i < n; ++i) {
      const Run& r = runs[static_cast<std::size_t>(i)];
      const bool informative = std::any_of(free.begin(), free.end(), [&](const Term* t) { return t->x(r) != 0.0; });
      if (informative) {
        rows.push_back(i);
      } else {
        ef.n_uninformative += 1;
        ef.max_uninformative_load = std::max(ef.max_uninformative_load, std::abs(y(i)));
      }
    }
    const int m = static_cast<int>(rows.size());
    ef.n_runs = m;
    if (ok && p > 0 && m <= p) {
      std::string names;
      for (const Term* t : free) names += (names.empty() ? "" : ", ") + std::string(t->name);
      problems.push_back(std::string(eq.quantity) + " equation: " + std::to_string(m) + " informative runs for " +
                         std::to_string(p) + " coefficients (" + names + "): need at least " +
                         std::to_string(p + 1) + " to fit and estimate errors");
      for (const Term* t : free) refused.emplace_back(t->name);
      ok = false;
    }
    if (!ok) {
      fit.equations.push_back(ef);
      continue;
    }
    if (p > 0) {
      Eigen::VectorXd ys(m);
      Eigen::MatrixXd A(m, p);
      for (int i = 0; i < m; ++i) {
        const Run& r = runs[static_cast<std::size_t>(rows[static_cast<std::size_t>(i)])];
        ys(i) = y(rows[static_cast<std::size_t>(i)]);
        for (int j = 0; j < p; ++j) A(i, j) = free[static_cast<std::size_t>(j)]->x(r) * r.V * r.V;
      }
      y = ys;
      const auto solve = [&](const Eigen::VectorXd& w, Eigen::VectorXd& x, Eigen::MatrixXd& cov, double& cond,
                             bool& rank_ok, Eigen::VectorXd& null_dir) {
        const Eigen::VectorXd sw = w.cwiseSqrt();
        Eigen::MatrixXd Aw = sw.asDiagonal() * A;
        const Eigen::VectorXd yw = sw.asDiagonal() * y;
        Eigen::VectorXd scale = Aw.colwise().norm().transpose();
        for (int j = 0; j < p; ++j) scale(j) = scale(j) > 0.0 ? scale(j) : 1.0;
        Aw = Aw * scale.cwiseInverse().asDiagonal();
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(Aw, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const Eigen::VectorXd s = svd.singularValues();
        cond = s(p - 1) > 0.0 ? s(0) / s(p - 1) : INFINITY;
        rank_ok = cond <= options.max_condition;
        null_dir = svd.matrixV().col(p - 1);
        if (!rank_ok) return;
        const Eigen::VectorXd xs = svd.solve(yw);
        x = xs.cwiseQuotient(scale);
        const Eigen::VectorXd rw = yw - Aw * xs;
        const double s2 = rw.squaredNorm() / (m - p);
        const Eigen::MatrixXd Vs = svd.matrixV() * s.cwiseInverse().asDiagonal();
        const Eigen::MatrixXd cov_s = s2 * Vs * Vs.transpose();
        cov = scale.cwiseInverse().asDiagonal() * cov_s * scale.cwiseInverse().asDiagonal();
      };
      Eigen::VectorXd x, null_dir;
      Eigen::MatrixXd cov;
      double cond = 0.0;
      bool rank_ok = false;
      Eigen::VectorXd w = Eigen::VectorXd::Ones(m);
      if (options.weighting == Weighting::kRelative) {
        for (int i = 0; i < m; ++i) {
          const double sd = sigma[static_cast<std::size_t>(rows[static_cast<std::size_t>(i)])].*eq.y;
          w(i) = 1.0 / (sd * sd);
        }
      }
      solve(w, x, cov, cond, rank_ok, null_dir);
      if (!rank_ok) {
        std::string names;
        for (int j = 0; j < p; ++j) {
          if (std::abs(null_dir(j)) > 0.1) {
            names += (names.empty() ? "" : " and ") + std::string(free[static_cast<std::size_t>(j)]->name);
            refused.emplace_back(free[static_cast<std::size_t>(j)]->name);
          }
        }
        problems.push_back(names + ": cannot be separated in the " + eq.quantity +
                           " equation, their regressors move together in these runs (condition number " +
                           fmt_g(cond) + " > " + fmt_g(options.max_condition) +
                           "); vary them independently or --fix one of them");
        fit.equations.push_back(ef);
        continue;
      }
      ef.condition = cond;
      const Eigen::VectorXd res = y - A * x;
      ef.rms_residual = std::sqrt(res.squaredNorm() / m);
      const double ss_tot = (y.array() - y.mean()).square().sum();
      ef.r_squared = ss_tot > 0.0 ? 1.0 - res.squaredNorm() / ss_tot : 1.0;
      for (int j = 0; j < p; ++j) {
        const Term* t = free[static_cast<std::size_t>(j)];
        fit.coefficients.*t->field = x(j);
        ef.coefficients.push_back({t->name, t->unit, x(j), std::sqrt(std::max(0.0, cov(j, j))), false});
      }
    }
    // Fixed ones listed too, in equation order.
    std::vector<CoefficientEstimate> ordered;
    for (const auto& t : eq.terms) {
      const auto it = options.fixed.find(t.name);
      if (it != options.fixed.end()) {
        ordered.push_back({t.name, t.unit, it->second, 0.0, true});
        continue;
      }
      for (const auto& c : ef.coefficients) {
        if (c.name == t.name) ordered.push_back(c);
      }
    }
    ef.coefficients = ordered;
    fit.equations.push_back(ef);
  }
}

}  // namespace

const std::vector<std::string>& hydro_coefficient_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& e : equations()) {
      for (const auto& t : e.terms) n.emplace_back(t.name);
    }
    return n;
  }();
  return names;
}

CoefficientFit fit_hydro_coefficients(const RunsTable& table, const FitOptions& options) {
  for (const auto& [name, value] : options.fixed) {
    const auto& names = hydro_coefficient_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      throw std::invalid_argument("--fix " + name + ": not a coefficient (one of " + all + ")");
    }
    if (!std::isfinite(value)) throw std::invalid_argument("--fix " + name + ": value is not finite");
  }
  const auto& runs = table.runs;
  std::vector<FlowFrameMeasurement> meas;
  meas.reserve(runs.size());
  for (const auto& r : runs) meas.push_back(to_flow_frame(r, table.frame));
  // Relative error model: each load component as measured (in the file's frame) has an error
  // proportional to its size (floored at 1 % of that component's largest value, so that runs where
  // a component is ~0 do not get unbounded weight), propagated to the flow frame through R_BW^T.
  std::vector<FlowFrameMeasurement> sigma(runs.size());
  {
    Eigen::Vector3d f_max = Eigen::Vector3d::Zero(), m_max = Eigen::Vector3d::Zero();
    for (const auto& r : runs) {
      f_max = f_max.cwiseMax(r.force.cwiseAbs());
      m_max = m_max.cwiseMax(r.moment.cwiseAbs());
    }
    const Eigen::Vector3d f_floor = (0.01 * f_max).cwiseMax(1e-6 * std::max(f_max.maxCoeff(), 1e-300));
    const Eigen::Vector3d m_floor = (0.01 * m_max).cwiseMax(1e-6 * std::max(m_max.maxCoeff(), 1e-300));
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Run& r = runs[i];
      const Eigen::Matrix3d R = table.frame == ForceFrame::kBody ? flow_to_body(r.alpha, r.beta).eval()
                                                                  : Eigen::Matrix3d::Identity().eval();
      const Eigen::Vector3d sf = r.force.cwiseAbs().cwiseMax(f_floor);
      const Eigen::Vector3d sm = r.moment.cwiseAbs().cwiseMax(m_floor);
      // sigma_j^2 = sum_k R(k, j)^2 s_k^2
      const Eigen::Vector3d vf = R.cwiseAbs2().transpose() * sf.cwiseAbs2();
      const Eigen::Vector3d vm = R.cwiseAbs2().transpose() * sm.cwiseAbs2();
      sigma[i] = {std::sqrt(vf(0)), std::sqrt(vf(1)), std::sqrt(vf(2)), std::sqrt(vm(0)), std::sqrt(vm(1)),
                  std::sqrt(vm(2))};
    }
  }

  // With hydro.rate_damping_frame: flow (model/hydrodynamics.h) the body moment is M_b = R_BW T
  // within the linear limit, so T = R_BW^T M_b (to_flow_frame with d = 0), exactly. With body the
  // model applies the rate damping (K_p p, K_q q, K_r r) V^2 about the BODY axes and rotates only
  // the rest: M_b = R_BW (T - d) + d, so T = R_BW^T (M_b - d) + d, which needs the damping d:
  // iterate from d = 0 (the correction (I - R_BW^T) d vanishes where the rates or the angles do).
  CoefficientFit fit;
  std::vector<std::string> problems;
  std::vector<std::string> refused;
  for (int iter = 0; iter < 50; ++iter) {
    fit = CoefficientFit{};
    problems.clear();
    refused.clear();
    fit_equations(runs, meas, sigma, options, fit, problems, refused);
    fit.coefficients.rate_damping_frame = options.rate_damping_frame;
    if (table.frame == ForceFrame::kFlow || options.rate_damping_frame == RateDampingFrame::kFlow ||
        !problems.empty())
      break;
    double change = 0.0, size = 0.0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Run& r = runs[i];
      const Eigen::Vector3d d =
          Eigen::Vector3d(fit.coefficients.K_p * r.p, fit.coefficients.K_q * r.q, fit.coefficients.K_r * r.r) * r.V *
          r.V;
      const FlowFrameMeasurement m = to_flow_frame(r, table.frame, d);
      change = std::max({change, std::abs(m.T1 - meas[i].T1), std::abs(m.T2 - meas[i].T2), std::abs(m.T3 - meas[i].T3)});
      size = std::max({size, std::abs(m.T1), std::abs(m.T2), std::abs(m.T3)});
      meas[i] = m;
    }
    if (change <= 1e-13 * size) break;
  }
  if (!problems.empty()) {
    std::string msg = "the runs cannot identify " + std::to_string(refused.size()) + " coefficient(s):";
    for (const auto& pr : problems) msg += "\n  - " + pr;
    throw IdentifiabilityError(msg, refused);
  }
  return fit;
}

}  // namespace glider::model::identification
