# ROGUE, Leonard & Graver's laboratory glider (Leonard & Graver 2001, "Model-based feedback
# control of autonomous underwater gliders", IEEE J. Oceanic Eng. 26(4); values as transcribed by
# OpenMAUVe). Format: model/vehicles/README.md. PUBLISHED values are marked; everything the 2001
# paper does not give (it is a longitudinal-plane model) is ASSUMED and only affects the lateral
# and transient behaviour, not the published steady glides.
name: rogue

hull:
  mass: {value: 8.22, unit: kg}    # PUBLISHED: m_h
  # ASSUMED: inertia of an 8 kg hull about 0.9 m long with wings; not published.
  inertia: {value: [0.05, 0.25, 0.25], unit: kg m^2}
  length: {value: 0.90, unit: m}   # ASSUMED (free surface and range checks only)
  diameter: {value: 0.20, unit: m} # ASSUMED (free surface and range checks only)
  depth_rating: {value: 10.0, unit: m}  # ASSUMED: a laboratory tank vehicle (its 10 m tank, ballast.max_depth)

displaced_mass: {value: 11.22, unit: kg}      # PUBLISHED: m
nominal_density: {value: 1000.0, unit: kg/m^3} # ASSUMED: laboratory tank, fresh water

moving_mass:
  mass: {value: 2.0, unit: kg}      # PUBLISHED: m_bar
  # ASSUMED travel; the published glides need r_p1 = 0.0041 m and 0.022 m.
  r_p1_min: {value: -0.10, unit: m}
  r_p1_max: {value: 0.10, unit: m}
  r_p2: {value: 0.0, unit: m}
  r_p3: {value: 0.04, unit: m}      # PUBLISHED: r_p3
  rate_max: {value: 0.01, unit: m/s}              # ASSUMED
  position_gain: {value: 1.0, unit: 1/s}          # ASSUMED
  velocity_time_constant: {value: 0.05, unit: s}  # ASSUMED
  deadband: {value: 0.0001, unit: m}              # ASSUMED

trim_mass:
  mass: {value: 0.0, unit: kg}      # PUBLISHED model has no trim mass
  position: {value: [0.0, 0.0, 0.0], unit: m}

drop_weight:
  # ASSUMED (the published model has none): a 1.5 kg lead weight (132.3 cc at 11340 kg/m^3), part
  # of hull.mass while attached, released when the pump is dead. It lightens the vehicle by
  # 1.5 - 0.1323 * 1.000 = 1.368 kg, above the 1 kg the tank can make it heavy (m_b_max = 2 kg
  # against the neutral 1 kg). It sits only 2 cm below the CB: ROGUE's roll and pitch stiffness is
  # the moving mass's m_bar r_p3 = 0.08 kg m alone, and a weight lower down would take more of it
  # with it than the 0.03 kg m it takes here.
  mass: {value: 1.5, unit: kg}
  position: {value: [0.0, 0.0, 0.02], unit: m}
  volume: {value: 132.3, unit: cc}

ballast:
  # PUBLISHED model: ballast at the CB. m_b is the water in the tank: neutral at m_b = 1 kg
  # (m_h + m_bar + m_b = m), and the published |m0| = 0.36 kg glides need m_b = 1.36 / 0.64 kg.
  position: {value: [0.0, 0.0, 0.0], unit: m}
  m_b_min: {value: 0.0, unit: kg}          # ASSUMED tank size
  m_b_max: {value: 2.0, unit: kg}          # ASSUMED tank size
  rate_surface: {value: 0.02, unit: kg/s}  # ASSUMED
  rate_at_max_depth: {value: 0.02, unit: kg/s}  # ASSUMED (shallow tank: no fall-off)
  max_depth: {value: 10.0, unit: m}        # ASSUMED
  gain: {value: 1.0, unit: 1/s}            # ASSUMED
  deadband: {value: 0.0005, unit: kg}      # ASSUMED

rudder:
  # ROGUE steers by other means; a rudder with zero effect (K_SF_delta = K_N_delta = 0) is kept so
  # that the file has the same keys.
  limit: {value: 20.0, unit: deg}
  rate_max: {value: 20.0, unit: deg/s}
  gain: {value: 5.0, unit: 1/s}
  deadband: {value: 0.0, unit: deg}

added_mass:
  reference: centre_of_buoyancy
  nose_to_cb: {value: 0.45, unit: m}             # ASSUMED (unused with reference: centre_of_buoyancy)
  X_udot: {value: -2.0, unit: kg}                # PUBLISHED: m_f1 = 2 kg
  Y_vdot: {value: -14.0, unit: kg}               # ASSUMED equal to m_f3 (not published)
  Z_wdot: {value: -14.0, unit: kg}               # PUBLISHED: m_f3 = 14 kg
  K_pdot: {value: -0.02, unit: kg m^2/rad}       # ASSUMED
  M_qdot: {value: -0.10, unit: kg m^2/rad}       # ASSUMED
  N_rdot: {value: -0.10, unit: kg m^2/rad}       # ASSUMED

hydro:
  K_D0: {value: 18.0, unit: kg/m}          # PUBLISHED
  K_D: {value: 109.0, unit: kg/m/rad^2}    # PUBLISHED (positive in Leonard & Graver's convention)
  K_beta: {value: -20.0, unit: kg/m/rad}   # ASSUMED
  K_L0: {value: 0.0, unit: kg/m}           # PUBLISHED
  K_alpha: {value: 306.0, unit: kg/m/rad}  # PUBLISHED: K_L
  K_MR: {value: -5.0, unit: kg/rad}        # ASSUMED
  K_p: {value: -10.0, unit: kg s/rad}      # ASSUMED roll damping
  K_M0: {value: 0.0, unit: kg}             # PUBLISHED
  K_M: {value: -36.5, unit: kg/rad}        # PUBLISHED
  K_q: {value: -20.0, unit: kg s/rad}      # ASSUMED pitch damping
  K_MY: {value: 5.0, unit: kg/rad}         # ASSUMED
  K_r: {value: -10.0, unit: kg s/rad}      # ASSUMED yaw damping
  K_SF_delta: {value: 0.0, unit: kg/m/rad}
  K_N_delta: {value: 0.0, unit: kg/rad}
  drag_coefficient_floor: {value: 0.0, unit: kg/m}
  # ASSUMED: eq. 21-22 exactly up to 30 deg of attack/sideslip, tapered to 0 at 90 deg beyond
  # (the linear fits are not extrapolated to flow from the side or from behind).
  angle_linear_limit: {value: 30.0, unit: deg}
  # PUBLISHED model: Leonard & Graver fit K_M etc. to tank tests with the Munk moment
  # (m_f3 - m_f1) v1 v3 kept as a separate term of the dynamics (their steady-glide r_p1 contains it).
  static_moments_include_munk: false
  # PUBLISHED model: Leonard & Graver (2001) and Graver (2005) write eq. 22 as one moment vector in
  # the flow frame and rotate all of it, rate damping included, by R_BW (model/hydrodynamics.h).
  rate_damping_frame: flow
