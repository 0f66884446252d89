// glider-sim: the plant of model/ on the command line.
//   glider-sim run     --vehicle FILE --scenario FILE --out run.csv [--lcm-log run.lcmlog] [--plot DIR]
//   glider-sim steady  --vehicle FILE (--glide-angle-deg X (--speed V | --m0 M) | --m0 M --rp1 R)
//   glider-sim spiral  --vehicle FILE --rp1 R --mb M --rudder-deg D [--depth Z]
// Bad input (files, values, options) exits 2 with a message naming what is wrong; a run whose
// integration fails, or an output that cannot be written to its end, exits 1. Format of the scenario file: docs/simulation.md.
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "model/plant.h"
#include "model/steady_glide.h"
#include "model/steady_spiral.h"
#include "model/vehicle_params.h"
#include "output.h"
#include "runner.h"
#include "scenario.h"
#include "tools/cli_range.h"

extern char** environ;

namespace {

using namespace glider;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// Bad input: exit 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// An output that could not be written to its end (full disk, unwritable path): exit 1.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Standard output flushed and checked: `glider-sim steady > /dev/full` must not exit 0.
void finish_stdout() {
  std::cout.flush();
  if (!std::cout) throw OutputError("writing to standard output failed");
}

// A flat JSON object printed in insertion order. A steady state is a finite answer or none: a
// non-finite field means the inputs have none, and print() refuses it instead of writing null.
class Json {
 public:
  Json& num(const std::string& key, double v) {
    std::ostringstream s;
    if (std::isfinite(v)) s << std::setprecision(10) << v;
    else if (nonfinite_.empty()) nonfinite_ = key;
    items_.emplace_back(key, s.str());
    return *this;
  }
  Json& boolean(const std::string& key, bool v) {
    items_.emplace_back(key, v ? "true" : "false");
    return *this;
  }
  Json& str(const std::string& key, const std::string& v) {
    items_.emplace_back(key, "\"" + v + "\"");
    return *this;
  }
  void print(std::ostream& out) const {
    if (!nonfinite_.empty())
      throw InputError("no finite steady state for these inputs ('" + nonfinite_ + "' is not finite)");
    out << "{\n";
    for (std::size_t i = 0; i < items_.size(); ++i)
      out << "  \"" << items_[i].first << "\": " << items_[i].second << (i + 1 < items_.size() ? ",\n" : "\n");
    out << "}\n";
  }

 private:
  std::vector<std::pair<std::string, std::string>> items_;
  std::string nonfinite_;
};

model::VehicleParams load_vehicle(const std::string& path) {
  try {
    return model::load_vehicle_file(path);
  } catch (const model::VehicleFileError& e) {
    throw InputError(e.what());
  }
}

// Runs tools/plot/plot_run.py CSV DIR with the project's Python.
int run_plot(const std::string& csv, const std::string& dir) {
  const char* env_python = std::getenv("GLIDER_PYTHON");
  std::string python = env_python && *env_python ? env_python : GLIDER_DEFAULT_PYTHON;
  if (python.empty()) python = "python3";
  const std::string script = std::string(GLIDER_SOURCE_DIR) + "/tools/plot/plot_run.py";
  std::vector<std::string> args{python, script, csv, dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    std::cerr << "glider-sim: cannot start " << python << " for the plots\n";
    return 1;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "glider-sim: plotting failed\n";
    return 1;
  }
  return 0;
}

struct RunArgs {
  std::string vehicle, scenario, out, lcm_log, plot;
};

int cmd_run(const RunArgs& a) {
  const model::VehicleParams p = load_vehicle(a.vehicle);
  sim::Scenario sc;
  try {
    sc = sim::load_scenario_file(a.scenario);
  } catch (const sim::ScenarioError& e) {
    throw InputError(e.what());
  }
  std::unique_ptr<model::Plant> plant;
  try {
    plant = std::make_unique<model::Plant>(sim::make_plant(p, sc));
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("scenario '") + a.scenario + "' with vehicle '" + p.name + "': " + e.what());
  }
  std::ofstream csv(a.out);
  if (!csv) throw InputError("cannot write '" + a.out + "'");
  // Output checked as it goes (a full disk stops the run) and to its end (flush and close).
  std::unique_ptr<sim::LcmLogWriter> log;
  if (!a.lcm_log.empty()) {
    try {
      log = std::make_unique<sim::LcmLogWriter>(a.lcm_log);
    } catch (const std::runtime_error& e) {
      throw InputError(e.what());
    }
  }
  sim::write_csv_header(csv);
  const sim::RunSummary sum = sim::run_scenario(*plant, sc, [&](double t, const model::Plant& pl) {
    const sim::Sample s = sim::sample_of(t, pl);
    sim::write_csv_row(csv, s);
    if (!csv) throw OutputError("writing '" + a.out + "' failed (disk full?)");
    if (log) log->write(s);
  });
  csv.flush();
  csv.close();
  if (!csv) throw OutputError("writing '" + a.out + "' failed (disk full?)");
  if (log) log->close();
  log.reset();

  std::cout << std::fixed << std::setprecision(1);
  std::cout << "glider-sim run: " << (sc.name.empty() ? a.scenario : sc.name) << " with " << p.name << "\n"
            << "  simulated      " << sum.duration << " s (" << sum.steps << " steps of " << std::defaultfloat
            << sc.step << std::fixed << " s)\n"
            << "  final position x " << sum.final_position.x() << " m, y " << sum.final_position.y() << " m, z "
            << sum.final_position.z() << " m\n"
            << "  distance       " << sum.distance_travelled << " m along the path\n"
            << "  depth          " << sum.min_depth << " .. " << sum.max_depth << " m\n"
            << "  density        " << plant->environment().density(0.0) << " kg/m^3 at the surface, "
            << (sc.density_given ? "from the scenario" : "the vehicle's nominal (the scenario gives none)") << "\n"
            << "  max |roll|     " << sum.max_abs_roll * kDeg << " deg, max |pitch| " << sum.max_abs_pitch * kDeg
            << " deg\n"
            << "  wrote          " << a.out << (a.lcm_log.empty() ? "" : " and " + a.lcm_log) << "\n";
  if (sum.status != model::StepStatus::kOk) {
    std::cerr << "glider-sim: the integration stopped at t = " << sum.duration << " s: " << model::to_string(sum.status)
              << "\n";
    return 1;
  }
  finish_stdout();
  if (!a.plot.empty()) return run_plot(a.out, a.plot);
  return 0;
}

void glide_json(const model::SteadyGlide& g, const std::string& vehicle) {
  Json j;
  j.str("vehicle", vehicle)
      .num("xi", g.xi).num("xi_deg", g.xi * kDeg)
      .num("theta", g.theta).num("theta_deg", g.theta * kDeg)
      .num("alpha", g.alpha).num("alpha_deg", g.alpha * kDeg)
      .num("V", g.V).num("u", g.u).num("w", g.w)
      .num("horizontal_speed", g.horizontal_speed()).num("vertical_speed", g.vertical_speed())
      .num("m0", g.m0).num("m_b", g.m_b).num("r_p1", g.r_p1)
      .num("lift", g.lift).num("drag", g.drag)
      .boolean("r_p1_within_travel", g.r_p1_within_travel).boolean("m_b_within_pump", g.m_b_within_pump);
  j.print(std::cout);
}

struct SteadyArgs {
  std::string vehicle;
  double glide_angle_deg = std::nan(""), speed = std::nan(""), m0 = std::nan(""), rp1 = std::nan(""),
         density = 0.0;
};

int cmd_steady(const SteadyArgs& a) {
  const model::VehicleParams p = load_vehicle(a.vehicle);
  model::SteadyGlideOptions o;
  o.density = a.density;
  const bool has_xi = !std::isnan(a.glide_angle_deg), has_v = !std::isnan(a.speed), has_m0 = !std::isnan(a.m0),
             has_rp = !std::isnan(a.rp1);
  try {
    if (has_xi && has_v && !has_m0 && !has_rp)
      glide_json(model::solve_steady_glide(p, a.glide_angle_deg / kDeg, a.speed, o), p.name);
    else if (has_xi && has_m0 && !has_v && !has_rp)
      glide_json(model::solve_steady_glide_for_buoyancy(p, a.glide_angle_deg / kDeg, std::abs(a.m0), o), p.name);
    else if (has_m0 && has_rp && !has_xi && !has_v)
      glide_json(model::solve_glide_from_controls(p, a.m0, a.rp1, o), p.name);
    else
      throw InputError("give --glide-angle-deg with --speed or --m0, or --m0 with --rp1");
  } catch (const model::SteadyGlideError& e) {
    throw InputError(e.what());
  }
  finish_stdout();
  return 0;
}

struct SpiralArgs {
  std::string vehicle;
  double rp1 = 0.0, mb = 0.0, rudder_deg = 0.0, depth = 50.0;
};

int cmd_spiral(const SpiralArgs& a) {
  const model::VehicleParams p = load_vehicle(a.vehicle);
  model::Environment env;
  env.set_density(p.nominal_density);
  model::IntegratorSettings st;
  st.method = model::IntegratorMethod::kDormandPrince45;  // the solver only evaluates the dynamics
  const model::Plant plant(p, env, st);
  model::SteadySpiralOptions o;
  o.depth = a.depth;
  model::SteadySpiral s;
  try {
    s = model::solve_steady_spiral(plant, {a.rp1, a.mb, a.rudder_deg / kDeg}, o);
  } catch (const model::SteadySpiralError& e) {
    throw InputError(e.what());
  }
  Json j;
  j.str("vehicle", p.name)
      .num("r_p1", s.controls.r_p1).num("m_b", s.controls.m_b)
      .num("delta_r", s.controls.delta_r).num("delta_r_deg", s.controls.delta_r * kDeg)
      .num("V", s.V)
      .num("alpha", s.alpha).num("alpha_deg", s.alpha * kDeg)
      .num("beta", s.beta).num("beta_deg", s.beta * kDeg)
      .num("phi", s.phi).num("phi_deg", s.phi * kDeg)
      .num("theta", s.theta).num("theta_deg", s.theta * kDeg)
      .num("xi", s.xi).num("xi_deg", s.xi * kDeg)
      .num("turn_rate", s.turn_rate).num("turn_rate_deg", s.turn_rate * kDeg)
      .num("radius", s.radius)
      .num("horizontal_speed", s.horizontal_speed).num("vertical_speed", s.vertical_speed)
      .num("u", s.v.x()).num("v", s.v.y()).num("w", s.v.z())
      .num("p", s.omega.x()).num("q", s.omega.y()).num("r", s.omega.z())
      .num("depth", a.depth).num("residual", s.residual);
  j.print(std::cout);
  finish_stdout();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"glider-sim: the Leonard & Graver glider plant (paper eq. 1-22) on the command line"};
  app.require_subcommand(1);
  int rc = 0;

  RunArgs run;
  CLI::App* r = app.add_subcommand("run", "simulate a scenario; CSV (and LCM log) of the truth");
  r->add_option("--vehicle", run.vehicle, "vehicle file (model/vehicles/*.yaml)")->required()->check(CLI::ExistingFile);
  r->add_option("--scenario", run.scenario, "scenario file (docs/simulation.md)")->required()->check(CLI::ExistingFile);
  r->add_option("--out", run.out, "CSV output: t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rp1,rp2,rp3,m_b,delta_r")->required();
  r->add_option("--lcm-log", run.lcm_log, "LCM log of the same data (channel GLIDER_TRUTH, vehicle_state_t)");
  r->add_option("--plot", run.plot, "folder for PNG plots (tools/plot/plot_run.py)");
  r->callback([&] { rc = cmd_run(run); });

  SteadyArgs steady;
  CLI::App* s = app.add_subcommand("steady", "steady wings-level glide (Leonard & Graver), as JSON");
  s->add_option("--vehicle", steady.vehicle, "vehicle file")->required()->check(CLI::ExistingFile);
  s->add_option("--glide-angle-deg", steady.glide_angle_deg, "glide path angle xi, deg (< 0 descending)")
      ->check(tools::finite_in(-90.0, 90.0, "deg"));
  s->add_option("--speed", steady.speed, "speed through the water V, m/s (> 0)")
      ->check(tools::finite_in(0.0, 10.0, "m/s", true));
  s->add_option("--m0", steady.m0, "net buoyancy m0, kg (> 0 heavy; with the glide angle only |m0| counts)")
      ->check(tools::finite_in(-1000.0, 1000.0, "kg"));
  s->add_option("--rp1", steady.rp1, "moving-mass position r_p1, m (with --m0: the glide these controls fly)")
      ->check(tools::finite_in(-10.0, 10.0, "m"));
  s->add_option("--density", steady.density, "water density, kg/m^3 (default: the vehicle's nominal)")
      ->check(tools::finite_in(900.0, 1250.0, "kg/m^3"));
  s->callback([&] { rc = cmd_steady(steady); });

  SpiralArgs spiral;
  CLI::App* sp = app.add_subcommand("spiral", "steady spiral at fixed controls, as JSON");
  sp->add_option("--vehicle", spiral.vehicle, "vehicle file")->required()->check(CLI::ExistingFile);
  sp->add_option("--rp1", spiral.rp1, "moving-mass position r_p1, m")->required()->check(tools::finite_in(-10.0, 10.0, "m"));
  sp->add_option("--mb", spiral.mb, "ballast m_b, kg (> 0 heavy)")->required()->check(tools::finite_in(-1000.0, 1000.0, "kg"));
  sp->add_option("--rudder-deg", spiral.rudder_deg, "rudder angle, deg (> 0 turns to starboard)")
      ->required()
      ->check(tools::finite_in(-90.0, 90.0, "deg"));
  sp->add_option("--depth", spiral.depth, "depth of the spiral, m (default 50)")
      ->check(tools::finite_in(0.0, 11000.0, "m"));
  sp->callback([&] { rc = cmd_spiral(spiral); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "glider-sim: error: " << e.what() << "\n";
    return 2;
  } catch (const OutputError& e) {
    std::cerr << "glider-sim: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "glider-sim: error: " << e.what() << "\n";
    return 1;
  }
  return rc;
}
