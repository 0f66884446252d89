#pragma once
// A glider flight log as the flight-model fit needs it: one time base with pressure, pitch,
// buoyancy-engine volume and in-situ density, plus what is derived from it (depth, measured
// vertical velocity, dive/climb cycles). Parsing works on text streams; opening files is the
// caller's job (model/ does no file I/O).
//
// Units and signs (SI inside):
//   time_s          s, strictly increasing (duplicates are dropped by make_series)
//   pressure_pa     Pa, gauge (0 at the surface)
//   pitch_rad       rad, > 0 nose up (already corrected for any known sensor scale/offset)
//   ballast_m3      m^3 of buoyancy-engine volume, > 0 more buoyant (Slocum ballast_cc * 1e-6)
//   density_kgm3    kg/m^3, in-situ
//   speed_mps       m/s speed through water from an independent sensor (DVL), NaN where none
//   temperature_degc deg C water temperature (the hull's thermal expansion), NaN where none
#include <istream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace glider::model::identification {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kGravity = 9.81;  // m/s^2, as in the Slocum / Seaglider flight models

// A CSV table by column name; empty fields become NaN. Throws std::runtime_error naming the line
// and column on a non-numeric field, a ragged row or an empty table.
struct CsvTable {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows() const;
  bool has(const std::string& name) const { return columns.count(name) > 0; }
  // Throws std::runtime_error "<what>: column '<name>' missing (have: ...)".
  const std::vector<double>& at(const std::string& name, const std::string& what) const;
};
// Reads a header line and numeric rows. Non-numeric columns (e.g. a text phase) are allowed when
// listed in text_columns and are then skipped. source names the input in error messages.
CsvTable parse_csv(std::istream& in, const std::string& source,
                   const std::vector<std::string>& text_columns = {});

struct FlightSeries {
  std::vector<double> time_s, pressure_pa, pitch_rad, ballast_m3, density_kgm3, speed_mps, temperature_degc;
  std::size_t size() const { return time_s.size(); }
};

// Linear interpolation of (t, v) at tq over the finite samples of v; outside the range of those
// it holds the end value. All NaN in -> all NaN out. Pre-condition: t increasing.
std::vector<double> interpolate_finite(const std::vector<double>& t, const std::vector<double>& v,
                                       const std::vector<double>& tq);

// Checks lengths and finiteness and drops rows whose time does not increase or whose pressure,
// pitch, ballast or density is NaN. Throws std::runtime_error with a clear message when fewer
// than min_rows remain or when the log holds no dive (pressure never exceeds 3 dbar).
FlightSeries clean_series(FlightSeries s, std::size_t min_rows = 50);

// Derived signals on the series' time base.
struct FlightDerived {
  std::vector<double> depth_m;   // P / (rho g), m, positive down
  std::vector<double> w_meas;    // m/s, > 0 up: -dP/dt / (rho g), centred over +-half_window_s
  std::vector<int> cycle;        // dive-climb cycle (0, 1, ...) under water, -1 at the surface; a
                                 // cycle starts on leaving the surface or at a top inflection
  int n_cycles = 0;
  // w_meas[i] is the mean vertical velocity over samples [diff_lo[i], diff_hi[i]] (equal: none).
  std::vector<std::size_t> diff_lo, diff_hi;
};
// surface_depth_m: shallower than this counts as the surface (cycles are the under-water spans).
FlightDerived derive(const FlightSeries& s, double half_window_s = 4.0, double surface_depth_m = 1.0);

// The measurement operator of w_meas applied to a modelled vertical velocity w (m/s, > 0 up): its
// time mean over each sample's difference window (trapezoidal), so that model and measurement are
// smoothed alike. NaN where w_meas has no window.
std::vector<double> as_measured(const FlightSeries& s, const FlightDerived& d, const std::vector<double>& w);

// The series with pitch and ballast taken delay_s earlier (delay_s > 0: the actuator and attitude
// records lag the pressure record's clock by delay_s), linearly interpolated.
FlightSeries delayed_inputs(const FlightSeries& s, double delay_s);

}  // namespace glider::model::identification
