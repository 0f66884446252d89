# The seed paper's Section 5 open-loop run (its Figures 6-8), for glider-sim and `tools/glider hil`.
# Format: docs/simulation.md. Units SI unless the key says _deg.
#
# Paper: rudder +20 deg from 50 to 210 s, -20 deg from 210 to 410 s, 0 otherwise; the moving mass
# switches between r_p = [+a, 0, 0] and [-a, 0, 0] and m_b between +0.5 and -0.5 kg every 30 s;
# 500 s from rest, x = y = z = 0, phi = theta = psi = 0, nu = 0.
# Phase: heavy (m_b > 0) goes with the mass forward (nose down), so that both dive together; the
# run starts with that half (the paper's order: r_p = [0.3,0,0] and m_b = 0.5 first).
# Amplitude: the paper's a = 0.3 m. The vehicle's ASSUMED values and the start depth come from
# tools/sim/fit_paper_scenario.py: see docs/simulation.md ("The paper scenario").
name: paper_open_loop
duration: 500.0
step: 0.01
integrator: rk4
output_interval: 0.1
initial_state:
  # m NED: at rest 10 m down (FIT): the paper starts at z = 0, but then the climbs of the second half
  # reach the surface and the hull breaks it; from 10 m the whole run stays submerged (10.0-28.0 m).
  position: [0.0, 0.0, 10.0]
  euler_deg: [0.0, 0.0, 0.0]
  velocity_body: [0.0, 0.0, 0.0]
  omega_body: [0.0, 0.0, 0.0]
environment:
  density: 1030.0               # kg/m^3 (paper section 4.1)
  current_ned: [0.0, 0.0, 0.0]
commands:
  delta_r_deg:
    segments:
      - {t: 0.0, value: 0.0}
      - {t: 50.0, value: 20.0}
      - {t: 210.0, value: -20.0}
      - {t: 410.0, value: 0.0}
  r_p1:
    square: {period: 60.0, high: 0.3, low: -0.3, first: high}   # a = 0.3 m (paper Section 5)
  m_b:
    square: {period: 60.0, high: 0.5, low: -0.5, first: high}
