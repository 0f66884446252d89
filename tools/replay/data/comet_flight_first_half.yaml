# Flight model identified by glider-ident flight from ../shared/data/real-glider/slocum_comet_2016-06-23_ctd_flight.csv
# (docs/flight_model.md). Values after '#' are standard errors (inflated for serially
# correlated residuals) or 'fixed' when the parameter was not fitted.
flight_model:
  model: dynamic
  mass: 70.0000            # kg, fixed
  V_g: 0.069625650       # m^3 +- 4.41e-06
  C_D0: 0.1553799         # - +- 0.00148
  a_h: 3.800000           # 1/rad hull lift slope fixed
  a_w: 3.7343             # 1/rad wing lift slope (from AR, sweep)
  C_D1: 10.4926            # 1/rad^2 induced drag
  epsilon: 8.6764e-10         # 1/Pa hull compressibility +- 2.53e-10
  pitch_scale: 1.000000   # - fixed
  pitch_offset: 0.0000000  # rad fixed
  V_air: 0           # m^3 trapped air at the surface fixed
  alpha_T: 0         # 1/K hull thermal expansion fixed
  T_ref: 10.000           # deg C, V_g is the volume at this temperature
  S: 0.1000               # m^2
  aspect_ratio: 7.000
  sweep: 0.7504916        # rad
  oswald: 0.800
  C_D1_hull: 9.700       # 1/rad^2
  k1: 0.200              # added-mass fraction along the hull
  k2: 0.920              # added-mass fraction across the hull
  density_reference: 1005.52   # kg/m^3 mean in-situ density of the log
  input_delay_s: 1.500      # s pitch/ballast record behind the pressure record
  # The same as the hydrodynamic coefficients of eq. 21 (D = (K_D0 + K_D alpha^2) V^2,
  # L = K_alpha alpha V^2) at density_reference:
  hydro_equivalent:
    K_D0: 7.81190          # kg/m
    K_D: 527.52895           # kg/m/rad^2
    K_alpha: 378.79382       # kg/m/rad
  validation:
    split_time_s: 1466708070.950
    w_rms_mps: 0.01310
    w_bias_mps: -0.00132
    U_rms_mps: 0.01693
    U_bias_mps: -0.00127
