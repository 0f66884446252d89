#include "model/identification/flight_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace glider::model::identification {

namespace {

struct ParamInfo {
  const char* name;
  double FlightParams::*member;
  double scale;  // typical uncertainty: step for the Jacobian and LM scaling
  double lo, hi; // physical bounds
};

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> t = {
      {"C_D0", &FlightParams::C_D0, 0.01, 0.01, 2.0},
      {"V_g", &FlightParams::V_g, 1e-5, 1e-3, 10.0},
      {"a_h", &FlightParams::a_h, 0.3, 0.0, 20.0},
      {"epsilon", &FlightParams::epsilon, 1e-10, -1e-8, 1e-8},
      {"pitch_scale", &FlightParams::pitch_scale, 0.01, 0.5, 1.5},
      {"pitch_offset", &FlightParams::pitch_offset, 0.005, -0.15, 0.15},
      {"V_air", &FlightParams::V_air, 1e-5, 0.0, 1e-3},
      {"alpha_T", &FlightParams::alpha_T, 1e-5, -1e-3, 1e-3},
  };
  return t;
}

const ParamInfo& info(const std::string& name) {
  for (const auto& p : param_table()) {
    if (name == p.name) return p;
  }
  std::string all;
  for (const auto& p : param_table()) all += std::string(all.empty() ? "" : ", ") + p.name;
  throw std::runtime_error("flight fit: unknown parameter '" + name + "' (fittable: " + all + ")");
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

const std::vector<std::string>& fittable_parameters() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& p : param_table()) n.emplace_back(p.name);
    return n;
  }();
  return names;
}

Stat misfit(const std::vector<double>& model, const std::vector<double>& measured,
            const std::vector<unsigned char>& mask) {
  Stat st;
  double s = 0.0, s2 = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    if (!mask[i] || !std::isfinite(measured[i]) || !std::isfinite(model[i])) continue;
    const double e = model[i] - measured[i];
    s += e;
    s2 += e * e;
    ++st.n;
  }
  if (st.n > 0) {
    st.bias = s / static_cast<double>(st.n);
    st.rms = std::sqrt(s2 / static_cast<double>(st.n));
  }
  return st;
}

double split_time_at_fraction(const FlightSeries& s, const FlightDerived& d, double fraction, bool surfacing_only) {
  if (!(fraction > 0.0 && fraction < 1.0)) {
    throw std::runtime_error("flight fit: fit fraction must be in (0, 1), got " + std::to_string(fraction));
  }
  const double t0 = s.time_s.front(), t1 = s.time_s.back();
  const double target = t0 + fraction * (t1 - t0);
  std::size_t i = 0;
  while (i < s.size() && s.time_s[i] < target) ++i;
  // Finish the yo under way: stop at the next surfacing or top inflection (pitch from nose up to
  // nose down), whichever comes first, so that logs with several yos per surfacing split too;
  // surfacing_only: at the next surfacing (the dynamic state starts from rest in both parts).
  const auto top_inflection = [&](std::size_t k) {
    return !surfacing_only && k > 0 && s.pitch_rad[k - 1] > 0.0 && s.pitch_rad[k] <= 0.0;
  };
  while (i < s.size() && d.cycle[i] >= 0 && !top_inflection(i)) ++i;
  if (i + 100 >= s.size()) {
    throw std::runtime_error(std::string("flight fit: no surfacing") + (surfacing_only ? "" : " or top inflection") +
                             " after " + std::to_string(fraction) +
                             " of the log leaves data to validate on (try a smaller fraction)");
  }
  return s.time_s[i];
}

namespace {

FitReport fit_once(const FlightSeries& s, const FlightDerived& d, const FlightParams& initial,
                   double split_time_s, const FlightFitOptions& opt) {
  const std::size_t n = s.size();
  FitReport rep;
  rep.params = initial;
  rep.split_time_s = split_time_s;
  std::vector<const ParamInfo*> par;
  for (const auto& name : opt.parameters) {
    const ParamInfo* pi = &info(name);
    if (std::find(par.begin(), par.end(), pi) != par.end()) {
      throw std::runtime_error("flight fit: parameter '" + name + "' given twice");
    }
    par.push_back(pi);
  }
  if (par.empty()) throw std::runtime_error("flight fit: no parameters to fit");

  rep.fit_mask.assign(n, 0);
  rep.validation_mask.assign(n, 0);
  int fit_c0 = -1, fit_c1 = -1, val_c0 = -1, val_c1 = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const bool under = d.cycle[i] >= 0 && std::isfinite(d.w_meas[i]);
    if (!under) continue;
    if (s.time_s[i] < split_time_s) {
      if (d.depth_m[i] >= opt.fit_min_depth_m) rep.fit_mask[i] = 1;
      if (fit_c0 < 0) fit_c0 = d.cycle[i];
      fit_c1 = d.cycle[i];
    } else {
      if (d.depth_m[i] >= opt.eval_min_depth_m) rep.validation_mask[i] = 1;
      if (val_c0 < 0) val_c0 = d.cycle[i];
      val_c1 = d.cycle[i];
    }
  }
  rep.fit_cycles = fit_c0 < 0 ? 0 : fit_c1 - fit_c0 + 1;
  rep.validation_cycles = val_c0 < 0 ? 0 : val_c1 - val_c0 + 1;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < n; ++i) if (rep.fit_mask[i]) idx.push_back(i);
  std::vector<std::size_t> idx_u;
  if (opt.speed_weight > 0.0) {
    for (std::size_t i : idx) if (std::isfinite(s.speed_mps[i])) idx_u.push_back(i);
  }
  const std::size_t p = par.size();
  if (idx.size() < 10 * p + 20) {
    throw std::runtime_error("flight fit: only " + std::to_string(idx.size()) +
                             " under-water samples deeper than " + std::to_string(opt.fit_min_depth_m) +
                             " m before the split: too few to fit " + std::to_string(p) + " parameters");
  }
  const std::size_t m = idx.size() + idx_u.size();

  auto residuals = [&](const FlightParams& fp, Eigen::VectorXd& r) {
    const FlightPrediction pr = predict(fp, s, opt.model, opt.surface_depth_m);
    const std::vector<double> wm = opt.measurement_operator ? as_measured(s, d, pr.w) : pr.w;
    r.resize(static_cast<Eigen::Index>(m));
    Eigen::Index k = 0;
    for (std::size_t i : idx) r(k++) = std::isfinite(wm[i]) ? wm[i] - d.w_meas[i] : 0.0;
    for (std::size_t i : idx_u) r(k++) = opt.speed_weight * (pr.U[i] - s.speed_mps[i]);
  };
  auto get = [&](const FlightParams& fp) {
    Eigen::VectorXd x(static_cast<Eigen::Index>(p));
    for (std::size_t j = 0; j < p; ++j) x(static_cast<Eigen::Index>(j)) = fp.*(par[j]->member) / par[j]->scale;
    return x;
  };
  auto set = [&](FlightParams& fp, const Eigen::VectorXd& x) {
    for (std::size_t j = 0; j < p; ++j) {
      fp.*(par[j]->member) = std::clamp(x(static_cast<Eigen::Index>(j)) * par[j]->scale, par[j]->lo, par[j]->hi);
    }
  };
  // Huber weights from the current residuals (IRLS), scale from the MAD of the w residuals.
  auto weights = [&](const Eigen::VectorXd& r) {
    Eigen::VectorXd wt = Eigen::VectorXd::Ones(r.size());
    if (opt.huber_k <= 0.0) return wt;
    std::vector<double> a(static_cast<std::size_t>(r.size()));
    for (Eigen::Index k = 0; k < r.size(); ++k) a[static_cast<std::size_t>(k)] = std::fabs(r(k));
    const double sigma = std::max(1.4826 * median(a), 1e-6);
    for (Eigen::Index k = 0; k < r.size(); ++k) {
      const double e = std::fabs(r(k)) / sigma;
      if (e > opt.huber_k) wt(k) = opt.huber_k / e;
    }
    return wt;
  };
  auto cost = [&](const Eigen::VectorXd& r, const Eigen::VectorXd& wt) { return (wt.array() * r.array().square()).sum(); };

  FlightParams cur = initial;
  set(cur, get(cur));
  Eigen::VectorXd x = get(cur), r;
  residuals(cur, r);
  Eigen::VectorXd wt = weights(r);
  double lambda = 1e-3;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(p));
  auto jacobian = [&](const Eigen::VectorXd& x0) {
    for (std::size_t j = 0; j < p; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      const double h = 1e-2;  // in scaled units: 1% of the parameter's typical uncertainty
      Eigen::VectorXd xp = x0, xm = x0;
      xp(jj) += h;
      xm(jj) -= h;
      FlightParams fp = cur, fm = cur;
      set(fp, xp);
      set(fm, xm);
      Eigen::VectorXd rp, rm;
      residuals(fp, rp);
      residuals(fm, rm);
      const double span = (fp.*(par[j]->member) - fm.*(par[j]->member)) / par[j]->scale;
      J.col(jj) = span != 0.0 ? Eigen::VectorXd((rp - rm) / span) : Eigen::VectorXd::Zero(r.size());
    }
  };
  for (rep.iterations = 0; rep.iterations < opt.max_iterations; ++rep.iterations) {
    jacobian(x);
    const Eigen::MatrixXd A = J.transpose() * wt.asDiagonal() * J;
    const Eigen::VectorXd g = J.transpose() * (wt.array() * r.array()).matrix();
    const double c0 = cost(r, wt);
    bool improved = false;
    Eigen::VectorXd step;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Eigen::MatrixXd Ad = A;
      Ad.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
      step = Ad.ldlt().solve(-g);
      Eigen::VectorXd xn = x + step;
      FlightParams fn = cur;
      set(fn, xn);
      Eigen::VectorXd rn;
      residuals(fn, rn);
      if (cost(rn, wt) < c0) {
        x = get(fn);
        cur = fn;
        r = rn;
        lambda = std::max(lambda / 5.0, 1e-9);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    const Eigen::VectorXd wt_new = weights(r);
    const double wchange = (wt_new - wt).cwiseAbs().maxCoeff();
    wt = wt_new;
    if (!improved || (step.cwiseAbs().maxCoeff() < 1e-4 && wchange < 1e-3)) {
      rep.converged = true;
      break;
    }
  }
  rep.params = cur;

  // Standard errors: sigma^2 (J' W J)^-1, sigma^2 from the weighted residuals, inflated for the
  // serial correlation of residuals of a 1 Hz log (lag-1 autocorrelation rho1 of consecutive fit
  // samples: variance factor (1 + rho1) / (1 - rho1)).
  jacobian(x);
  const Eigen::MatrixXd A = J.transpose() * wt.asDiagonal() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < static_cast<Eigen::Index>(p)) {
    throw std::runtime_error("flight fit: the data do not identify all of the parameters (singular "
                             "normal matrix); fit fewer parameters");
  }
  const double dof = static_cast<double>(m) - static_cast<double>(p);
  const double sigma2 = cost(r, wt) / std::max(dof, 1.0);
  double num = 0.0, den = 0.0;
  for (Eigen::Index k = 0; k + 1 < static_cast<Eigen::Index>(idx.size()); ++k) {
    num += r(k) * r(k + 1);
    den += r(k) * r(k);
  }
  const double rho1 = den > 0.0 ? std::clamp(num / den, 0.0, 0.99) : 0.0;
  rep.inflation = std::sqrt((1.0 + rho1) / (1.0 - rho1));
  const Eigen::MatrixXd cov = lu.inverse() * sigma2 * rep.inflation * rep.inflation;
  for (std::size_t j = 0; j < p; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    rep.standard_error[par[j]->name] = std::sqrt(std::max(cov(jj, jj), 0.0)) * par[j]->scale;
    rep.correlation_with_first[par[j]->name] = cov(jj, 0) / std::sqrt(std::max(cov(jj, jj) * cov(0, 0), 1e-300));
  }

  rep.fit_cost = cost(r, wt);
  rep.prediction = predict(cur, s, opt.model, opt.surface_depth_m);
  rep.w_model = opt.measurement_operator ? as_measured(s, d, rep.prediction.w) : rep.prediction.w;
  rep.w_fit = misfit(rep.w_model, d.w_meas, rep.fit_mask);
  rep.w_validation = misfit(rep.w_model, d.w_meas, rep.validation_mask);
  rep.U_fit = misfit(rep.prediction.U, s.speed_mps, rep.fit_mask);
  rep.U_validation = misfit(rep.prediction.U, s.speed_mps, rep.validation_mask);
  // No-skill reference: the mean ascent and descent rates of the fit part, chosen by the sign of
  // the pitch (a constant-speed model).
  double up = 0.0, down = 0.0;
  std::size_t nu = 0, nd = 0;
  for (std::size_t i : idx) {
    if (s.pitch_rad[i] > 0.0) { up += d.w_meas[i]; ++nu; } else { down += d.w_meas[i]; ++nd; }
  }
  up = nu ? up / static_cast<double>(nu) : 0.0;
  down = nd ? down / static_cast<double>(nd) : 0.0;
  std::vector<double> ns(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    ns[i] = s.pitch_rad[i] > 0.0 ? up : down;
  }
  rep.w_validation_no_skill = misfit(ns, d.w_meas, rep.validation_mask);
  return rep;
}

}  // namespace

FitReport fit_flight_model(const FlightSeries& s, const FlightDerived& d, const FlightParams& initial,
                           double split_time_s, const FlightFitOptions& opt) {
  if (opt.input_delays_s.empty()) throw std::runtime_error("flight fit: no candidate input delay");
  FitReport best;
  FlightParams start = initial;
  for (double delay : opt.input_delays_s) {
    FitReport r = fit_once(delayed_inputs(s, delay), d, start, split_time_s, opt);
    r.input_delay_s = delay;
    // Compare delays by the plain w misfit of the fit part (the robust cost's scale differs).
    if (!(best.w_fit.rms <= r.w_fit.rms)) {
      best = std::move(r);
      start = best.params;  // warm start: neighbouring delays have nearly the same optimum
    }
  }
  return best;
}

}  // namespace glider::model::identification
