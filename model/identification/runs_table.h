#pragma once
// A table of CFD or tow-tank runs for identifying the coefficients of paper eq. 21-22: one row per
// run (alpha, beta, V, p, q, r, delta_r) with the measured force and moment on the vehicle about
// the CB, in the body or the flow frame. CSV format: docs/identification.md, section 2.1.
#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace glider::model::identification {

enum class ForceFrame {
  kBody,  // columns Fx, Fy, Fz (N), Mx, My, Mz (N m): body axes (x fwd, y stbd, z down)
  kFlow,  // columns D, SF, L (N), T1, T2, T3 (N m): eq. 21-22 with F_flow = (-D, SF, -L)
};

struct Run {
  int line = 0;            // line of the CSV it came from (1-based), for messages
  double alpha = 0.0;      // rad
  double beta = 0.0;       // rad
  double V = 0.0;          // m/s, > 0
  double p = 0.0;          // rad/s
  double q = 0.0;          // rad/s
  double r = 0.0;          // rad/s
  double delta_r = 0.0;    // rad
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // as in the file: (Fx,Fy,Fz) or (D,SF,L)
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // as in the file: (Mx,My,Mz) or (T1,T2,T3)
};

struct RunsTable {
  ForceFrame frame = ForceFrame::kBody;
  std::vector<Run> runs;
};

// Parses the CSV. `source` names the input in messages. Throws std::invalid_argument with the
// source, the line number and the column for: an unknown frame, an unknown or missing column, a
// column given twice, a non-numeric or non-finite value, a value outside its physical range (the
// range in the message; an angle column in radians holding degrees is caught so), a row with the
// wrong number of fields, no data rows.
RunsTable parse_runs_csv(std::istream& in, const std::string& source);

// Eq. 21-22 quantities of one run in the flow frame: D, SF, L (N) and T1, T2, T3 (N m). Body-frame
// runs are rotated with R_BW(alpha, beta)^T (model/hydrodynamics.h flow_to_body), the moments as
// T = R_BW^T (M_b - d) + d with d the body-axis rate damping (K_p p, K_q q, K_r r) V^2 that
// hydro_body_wrench does not rotate with hydro.rate_damping_frame: body (pass the current
// estimate; zero when unknown, and always zero for the flow frame, where M_b = R_BW T).
struct FlowFrameMeasurement {
  double D = 0.0, SF = 0.0, L = 0.0, T1 = 0.0, T2 = 0.0, T3 = 0.0;
};
FlowFrameMeasurement to_flow_frame(const Run& run, ForceFrame frame,
                                   const Eigen::Vector3d& body_axis_damping = Eigen::Vector3d::Zero());

}  // namespace glider::model::identification
