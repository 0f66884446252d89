# Flight model identified by glider-ident flight from ../shared/data/real-glider/seaglider_sg542_2016_dives304-317.csv
# (docs/flight_model.md). Values after '#' are standard errors (inflated for serially
# correlated residuals) or 'fixed' when the parameter was not fitted.
flight_model:
  model: dynamic
  mass: 53.1250            # kg, fixed
  V_g: 0.051643551       # m^3 +- 1.41e-06
  C_D0: 0.1346881         # - +- 0.00147
  a_h: 3.800000           # 1/rad hull lift slope fixed
  a_w: 3.7343             # 1/rad wing lift slope (from AR, sweep)
  C_D1: 10.4926            # 1/rad^2 induced drag
  epsilon: 4.49887e-10         # 1/Pa hull compressibility +- 5.52e-12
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
  density_reference: 1028.70   # kg/m^3 mean in-situ density of the log
  input_delay_s: 4.000      # s pitch/ballast record behind the pressure record
  # The same as the hydrodynamic coefficients of eq. 21 (D = (K_D0 + K_D alpha^2) V^2,
  # L = K_alpha alpha V^2) at density_reference:
  hydro_equivalent:
    K_D0: 6.92766          # kg/m
    K_D: 539.68660           # kg/m/rad^2
    K_alpha: 387.52366       # kg/m/rad
  validation:
    split_time_s: 1454396501.393
    w_rms_mps: 0.01006
    w_bias_mps: 0.00092
    U_rms_mps: nan
    U_bias_mps: nan
