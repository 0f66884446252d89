// glider-ident coefficients: the eq. 21-22 coefficients (and rudder terms) from a CSV of CFD or
// tow-tank runs by per-equation weighted least squares, with standard errors, residual RMS and
// R^2; optionally a vehicle-file fragment. With --synthesize it writes a synthetic campaign from a
// vehicle file instead. Method and CSV format: docs/identification.md, section 2.
#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "model/identification/cfd_synthesis.h"
#include "model/identification/coefficient_fit.h"
#include "model/identification/runs_table.h"
#include "model/vehicle_params.h"
#include "model/yaml_strict.h"
#include "tools/cli_range.h"

namespace glider::ident {

namespace {

namespace gi = glider::model::identification;

struct CoefficientsOptions {
  std::string runs;
  std::string out;
  std::vector<std::string> fix;
  std::string weighting = "relative";
  double max_condition = 1e6;
  // --synthesize
  std::string synthesize;
  std::string vehicle;
  double noise = 0.01;
  unsigned seed = 1;
  std::string frame = "body";
  std::string rate_damping_frame = "flow";  // hydro.rate_damping_frame the coefficients are for
};

// Paper Table 4 (no rudder terms in the paper).
double table4(const std::string& name) {
  const std::pair<const char*, double> t[] = {{"K_D0", 5.04},     {"K_D", -4.2863},   {"K_beta", -42.3403},
                                              {"K_L0", 0.7},      {"K_alpha", 95.3556}, {"K_MR", -16.7381},
                                              {"K_p", -174.3244}, {"K_M0", 0.392},    {"K_M", -40.2293},
                                              {"K_q", -117.804},  {"K_MY", 20.794},   {"K_r", -41.2834}};
  for (const auto& [n, v] : t) {
    if (name == n) return v;
  }
  return NAN;
}

gi::FitOptions fit_options(const CoefficientsOptions& o) {
  gi::FitOptions f;
  if (o.weighting == "relative") {
    f.weighting = gi::Weighting::kRelative;
  } else if (o.weighting == "uniform") {
    f.weighting = gi::Weighting::kUniform;
  } else {
    throw std::runtime_error("--weighting must be relative or uniform (got '" + o.weighting + "')");
  }
  f.max_condition = o.max_condition;
  if (o.rate_damping_frame == "flow") {
    f.rate_damping_frame = glider::model::RateDampingFrame::kFlow;
  } else if (o.rate_damping_frame == "body") {
    f.rate_damping_frame = glider::model::RateDampingFrame::kBody;
  } else {
    throw std::runtime_error("--rate-damping-frame must be flow or body (got '" + o.rate_damping_frame + "')");
  }
  for (const auto& kv : o.fix) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw std::runtime_error("--fix '" + kv + "': expected KEY=VALUE");
    const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(val.c_str(), &end);
    if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(v)) {
      throw std::runtime_error("--fix " + key + ": '" + val + "' is not a number");
    }
    f.fixed[key] = v;
  }
  return f;
}

void write_fragment(const std::string& path, const CoefficientsOptions& o, const gi::RunsTable& table,
                    const gi::CoefficientFit& fit) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  f << "# Hydrodynamic coefficients (paper eq. 21-22 + rudder) fitted by glider-ident coefficients from\n"
    << "# " << o.runs << " (" << table.runs.size() << " runs, " << o.weighting
    << " weighting). Merge into the vehicle file's hydro: section; the comments give the 1-sigma errors.\n"
    << "hydro:\n";
  for (const auto& eq : fit.equations) {
    for (const auto& c : eq.coefficients) {
      const std::string note =
          c.fixed ? "fixed with --fix, not identified" : fmt::format("+- {:.3g} (1 sigma), {} equation", c.sigma, eq.quantity);
      f << fmt::format("  {}: {{value: {:.8g}, unit: {}}}   # {}\n", c.name, c.value, c.unit, note);
    }
  }
  f << "  rate_damping_frame: " << o.rate_damping_frame << "   # the frame the rate terms were fitted in\n";
  f.close();  // checked to the end: a full disk shows at the flush
  if (!f) throw std::runtime_error("error writing '" + path + "' (disk full?)");
}

void synthesize(const CoefficientsOptions& o) {
  if (o.vehicle.empty()) throw std::runtime_error("--synthesize needs --vehicle FILE (the coefficients to use)");
  glider::model::VehicleParams vp;
  try {
    vp = glider::model::load_vehicle_file(o.vehicle);
  } catch (const glider::model::VehicleFileError& e) {
    throw std::runtime_error(std::string(e.what()) + " (" + o.vehicle + ")");
  }
  gi::CampaignOptions c;
  c.noise = o.noise;
  c.seed = o.seed;
  if (o.frame == "body") {
    c.frame = gi::ForceFrame::kBody;
  } else if (o.frame == "flow") {
    c.frame = gi::ForceFrame::kFlow;
  } else {
    throw std::runtime_error("--frame must be body or flow (got '" + o.frame + "')");
  }
  if (!(o.noise >= 0.0)) throw std::runtime_error("--noise must be >= 0");
  const gi::RunsTable t = gi::synthesize_campaign(vp.hydro, c);
  std::ofstream f(o.synthesize);
  if (!f) throw std::runtime_error("cannot write '" + o.synthesize + "'");
  gi::write_runs_csv(
      f, t,
      fmt::format("SYNTHETIC DATA, not CFD: made by `glider-ident coefficients --synthesize {} --vehicle {} "
                  "--noise {} --seed {} --frame {}`\n"
                  "from the vehicle file's hydro coefficients (paper Table 4 + the file's rudder terms) through\n"
                  "model/hydrodynamics.h (hydro_body_wrench), each load component times (1 + {} N(0,1)).\n"
                  "Campaign like the paper's SolidWorks Flow Simulation study at V = {} m/s: alpha and beta sweeps\n"
                  "(-20..20 deg), rotating runs (p, q, r) and rudder runs. Angles rad, rates rad/s, V m/s, N, N m.",
                  o.synthesize, o.vehicle, o.noise, o.seed, o.frame, o.noise, c.V));
  f.close();
  if (!f) throw std::runtime_error("error writing '" + o.synthesize + "' (disk full?)");
  fmt::print("wrote {} ({} runs, frame {})\n", o.synthesize, t.runs.size(), o.frame);
}

void run(const CoefficientsOptions& o) {
  if (!o.synthesize.empty()) {
    synthesize(o);
    return;
  }
  if (o.runs.empty()) throw std::runtime_error("--runs FILE is required (or --synthesize OUT --vehicle FILE)");
  const gi::FitOptions fo = fit_options(o);
  // A regular file of sane size only (a device or a huge file is refused before it is read).
  std::istringstream in(glider::model::strict::read_regular_file(o.runs));
  gi::RunsTable table;
  gi::CoefficientFit fit;
  try {
    table = gi::parse_runs_csv(in, o.runs);
    fit = gi::fit_hydro_coefficients(table, fo);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  fmt::print("glider-ident coefficients: {} ({} runs, frame {}, {} weighting)\n", o.runs, table.runs.size(),
             table.frame == gi::ForceFrame::kBody ? "body" : "flow", o.weighting);
  fmt::print("\n{:<4} {:<11} {:>12} {:>10} {:<11} {:>10} {:>9}\n", "eq", "coefficient", "estimate", "sigma", "unit",
             "Table 4", "diff/sig");
  for (const auto& eq : fit.equations) {
    for (const auto& c : eq.coefficients) {
      const double p = table4(c.name);
      const std::string paper = std::isnan(p) ? "-" : fmt::format("{:.6g}", p);
      const std::string z = c.fixed ? "fixed" : std::isnan(p) ? "-" : fmt::format("{:+.2f}", (c.value - p) / c.sigma);
      fmt::print("{:<4} {:<11} {:>12.6g} {:>10.3g} {:<11} {:>10} {:>9}\n", eq.quantity, c.name, c.value, c.sigma,
                 c.unit, paper, z);
    }
  }
  fmt::print("\n{:<4} {:<30} {:>5} {:>12} {:>9} {:>9} {:>14}\n", "eq", "", "runs", "RMS resid", "R^2", "cond",
             "max |y| at 0");
  for (const auto& eq : fit.equations) {
    const std::string unit = eq.quantity[0] == 'T' ? "N m" : "N";
    const std::string zero = eq.n_uninformative > 0
                                 ? fmt::format("{:.3g} {} ({})", eq.max_uninformative_load, unit, eq.n_uninformative)
                                 : "-";
    fmt::print("{:<4} {:<30} {:>5} {:>8.3g} {:<3} {:>9.6f} {:>9.3g} {:>14}\n", eq.quantity, eq.description, eq.n_runs,
               eq.rms_residual, unit, eq.r_squared, eq.condition, zero);
  }
  fmt::print("\nsigma: 1-sigma standard error from the weighted residual variance and (A^T W A)^-1.\n"
             "diff/sig: (estimate - Table 4) / sigma. max |y| at 0: the largest load among the runs where every\n"
             "regressor of that equation is zero (left out of its fit; the model predicts 0 there; count in ()).\n");
  if (!o.out.empty()) {
    write_fragment(o.out, o, table, fit);
    fmt::print("wrote {}\n", o.out);
  }
}

}  // namespace

void add_coefficients_command(CLI::App& app) {
  auto opts = std::make_shared<CoefficientsOptions>();
  auto* cmd = app.add_subcommand(
      "coefficients", "Force/moment coefficients of eq. 21-22 (+ rudder) from CFD or tow-tank runs by least squares");
  cmd->add_option("--runs", opts->runs, "CSV of runs (docs/identification.md section 2.1)");
  cmd->add_option("--out", opts->out, "write a vehicle-file fragment (YAML hydro: section) here");
  cmd->add_option("--fix", opts->fix, "KEY=VALUE: take a coefficient as known instead of fitting it (repeatable)");
  cmd->add_option("--weighting", opts->weighting, "relative (default: errors proportional to the loads) or uniform");
  cmd->add_option("--max-condition", opts->max_condition, "refuse designs worse conditioned than this (default 1e6)")
      ->check(glider::tools::finite_in(1.0, 1e16));
  cmd->add_option("--rate-damping-frame", opts->rate_damping_frame,
                  "frame of K_p p, K_q q, K_r r the coefficients are for: flow (default, the literature's) or body");
  cmd->add_option("--synthesize", opts->synthesize, "instead of fitting, write a synthetic campaign CSV here");
  cmd->add_option("--vehicle", opts->vehicle, "with --synthesize: vehicle file whose hydro coefficients to use");
  cmd->add_option("--noise", opts->noise, "with --synthesize: relative 1-sigma noise (default 0.01)")
      ->check(glider::tools::finite_in(0.0, 1.0));
  cmd->add_option("--seed", opts->seed, "with --synthesize: random seed (default 1)");
  cmd->add_option("--frame", opts->frame, "with --synthesize: body (default) or flow");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace glider::ident
