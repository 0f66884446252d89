name: every schedule kind
duration: 120
step: 0.05
integrator: dopri45
tolerance: {relative: 1.0e-6, absolute: 1.0e-8}
output_interval: 0.5
initial_state:
  position: [0, 0, 2]
  euler_deg: [0, -20, 45]
  velocity_body: [0.3, 0, 0.05]
  r_p1: 0.002
environment:
  density_profile: [[0, 1022], [50, 1025], [100, 1026]]
  current_profile: [[0, 0.1, 0.0, 0.0], [100, 0.05, 0.02, 0.0]]
  temperature: 12
  free_surface: true
commands:
  r_p1: {square: {period: 60, high: 0.005, low: -0.005, first: low, start: 10, end: 100, before: 0, after: 0}}
  m_b: {segments: [{t: 0, value: 0.2}, {t: 30, value: -0.2}, {t: 90, value: 0}]}
  delta_r_deg: {constant: 10}
