#pragma once
// A glider flight log as the flight-model fit needs it: one time base with pressure, pitch,
// buoyancy-engine volume and in-situ density, plus what is derived from it (depth, measured
// vertical velocity, dive/climb cycles). Parsing works on text streams; opening files is the
// caller's job (model/ does no file I/O).
//
// Units and signs (SI inside):
//   time_s          s, increasing: clean_series drops a repeated time (counted) and refuses one
//                   going back or jumping more than a day from its neighbour (line in the message)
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

// A CSV table by column name; empty fields (and "nan") become NaN, missing data. Throws
// std::runtime_error naming the line and column on a non-numeric or infinite field, a ragged row
// or an empty table.
struct CsvTable {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  std::vector<int> lines;  // source line (1-based) of each row, for messages
  std::size_t rows() const;
  bool has(const std::string& name) const { return columns.count(name) > 0; }
  // Throws std::runtime_error "<what>: column '<name>' missing (have: ...)".
  const std::vector<double>& at(const std::string& name, const std::string& what) const;
};
// Reads a header line and numeric rows; a column name given twice is refused. Non-numeric columns (e.g. a text phase) are allowed when
// listed in text_columns and are then skipped. source names the input in error messages.
CsvTable parse_csv(std::istream& in, const std::string& source,
                   const std::vector<std::string>& text_columns = {});

struct FlightSeries {
  std::vector<double> time_s, pressure_pa, pitch_rad, ballast_m3, density_kgm3, speed_mps, temperature_degc;
  std::vector<int> line;  // optional: source line of each sample (CsvTable::lines), for messages
  std::string source;     // optional: the file, for messages
  // optional: the file's column behind each series, for messages ("pitch" -> "pitch_rad"); keys
  // time, pressure, pitch, ballast, density, speed
  std::map<std::string, std::string> column;
  // What clean_series dropped, for the caller's summary (a log is never shortened silently).
  std::size_t dropped_incomplete = 0;      // a NaN in time, pressure, pitch, ballast or density
  std::size_t dropped_repeated_time = 0;   // the same time as the sample before
  std::size_t size() const { return time_s.size(); }
};

// Physical ranges clean_series holds each column to (SI). Outside them the column is in another
// unit (pitch in degrees, ballast in cc, pressure in dbar) and the log is refused naming it.
struct FlightLogRanges {
  double pitch_abs_max_rad = 1.5707963267948966;  // 90 deg
  double pressure_min_pa = -2.0e5, pressure_max_pa = 1.2e8;  // gauge; 12 km of sea water
  double ballast_abs_max_m3 = 0.01;               // 10 l of buoyancy engine
  double density_min = 900.0, density_max = 1250.0;
  double speed_max_mps = 10.0;
  double max_time_gap_s = 86400.0;                // more than a day between samples: a bad stamp
};

// Linear interpolation of (t, v) at tq over the finite samples of v; outside the range of those
// it holds the end value. All NaN in -> all NaN out. Pre-condition: t increasing.
std::vector<double> interpolate_finite(const std::vector<double>& t, const std::vector<double>& v,
                                       const std::vector<double>& tq);

// Checks lengths, units and time order. Drops (and counts) rows with a NaN in time, pressure,
// pitch, ballast or density and rows repeating the previous time. Throws std::runtime_error naming
// the line (or sample) and column for a value outside FlightLogRanges, a time going back, or a
// time more than max_time_gap_s after the previous one; and when fewer than min_rows remain or
// the log holds no dive (pressure never exceeds 3 dbar).
FlightSeries clean_series(FlightSeries s, std::size_t min_rows = 50, const FlightLogRanges& ranges = {});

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
