# UPPGlider, the vehicle of the seed paper ("CAD design and Identification of Hydrodynamic
# Parameters of an Underwater Glider Vehicle"). Format: model/vehicles/README.md.
# Every value is marked PAPER (with its table or section) or ASSUMED (with the reason).
# Values marked FIT come from the fit of the paper's Section 5 run (tools/sim/fit_paper_scenario.py).
name: uppglider

hull:
  # ASSUMED: m_h = 15 kg (Table 1 "Dough", the total vehicle mass at neutral ballast) minus the
  # moving mass and the trim mass below.
  mass: {value: 8.5, unit: kg}  # FIT (tools/sim/fit_paper_scenario.py): 15 - 0.5 - 6.0
  # ASSUMED: solid cylinder of m_h, radius 0.077 m, length 0.9 m about the CB:
  # Jxx = m r^2 / 2, Jyy = Jzz = m (3 r^2 + l^2) / 12. The paper gives no hull inertia.
  # Roll inertia with added mass is ~0.86 kg m^2 (< 1 kg m^2): with K_p = -174 the roll mode is stiff
  # (RK4 needs dt of a few hundredths of a second at 0.5-1 m/s; model/vehicles/README.md).
  inertia: {value: [0.025198, 0.586349, 0.586349], unit: kg m^2}  # FIT: the cylinder formula at m_h = 8.5 kg
  length: {value: 0.90, unit: m}      # PAPER: Section 2 and Table 1 (90 cm)
  diameter: {value: 0.154, unit: m}   # PAPER: Section 2 and Table 1 (15.4 cm)
  # PAPER: Table 1, "Operating depth 100m". Missions deeper than this are refused.
  depth_rating: {value: 100.0, unit: m}

# PAPER (Table 1): 15 kg vehicle, taken as neutrally buoyant at m_b = 0, so m = 15 kg. The paper's
# "Buoyancy 9 N" is read as the span of the buoyancy engine: 9 N / g = 0.92 kg, consistent with
# Section 5's m_b = +-0.5 kg (a 1 kg, 9.8 N span).
displaced_mass: {value: 15.0, unit: kg}
# PAPER: Section 4.1, rho = 1030 kg/m^3 (Table 3 and Table 4 are at this density).
nominal_density: {value: 1030.0, unit: kg/m^3}

moving_mass:
  # ASSUMED: small, since Section 5 swings r_p over +-0.3 m: m_bar g 0.3 m must stay comparable with
  # the pitch stiffness (~4 N m/rad from the trim lead) for that swing to give glides, not dives.
  # FIT (tools/sim/fit_paper_scenario.py, docs/simulation.md): 0.5 kg, the runner-up of the grid
  # (J = 1.51 against 1.20 for 0.25 kg, both meet every criterion), because with 0.25 kg the moving
  # mass cannot trim a -30 deg glide inside its +-0.3 m travel (it needs r_p1 = 0.36 m), which the
  # pitch controller will need.
  mass: {value: 0.5, unit: kg}
  # PAPER: Section 5 moves r_p between [0.3, 0, 0] and [-0.3, 0, 0]; the travel is set to exactly that.
  r_p1_min: {value: -0.30, unit: m}
  r_p1_max: {value: 0.30, unit: m}
  r_p2: {value: 0.0, unit: m}
  # ASSUMED: 2 cm below the CB, so that the moving mass adds roll and pitch stiffness (Section 2:
  # "roll remains close to zero due to the location of the CB and the CG").
  r_p3: {value: 0.02, unit: m}
  # ASSUMED: lead-screw drive, 5 cm/s (0.6 m of travel in 12 s, well inside Section 5's 30 s period).
  rate_max: {value: 0.05, unit: m/s}
  position_gain: {value: 1.0, unit: 1/s}               # ASSUMED: position loop of the drive
  velocity_time_constant: {value: 0.05, unit: s}       # ASSUMED: motor + screw speed response
  deadband: {value: 0.0005, unit: m}                   # ASSUMED: 0.5 mm encoder/position deadband

trim_mass:
  # ASSUMED: fixed lead low in the hull (Section 2: roll stays small "due to the location of the CB
  # and the CG"). FIT (tools/sim/fit_paper_scenario.py, docs/simulation.md): 6 kg at 7 cm below the
  # CB (inside the 7.7 cm hull radius), roll and pitch stiffness with the moving mass
  # (0.5 * 0.02 + 6.0 * 0.07) g = 4.22 N m/rad, the best of the grid for Section 5.
  mass: {value: 6.0, unit: kg}
  position: {value: [0.0, 0.0, 0.07], unit: m}

drop_weight:
  # ASSUMED (the paper has no drop weight): a 1.0 kg lead weight (88.2 cc at 11340 kg/m^3) in the
  # keel under the CB, released by the power node's burn wire when the pump is dead. Dropping it
  # lightens the vehicle by 1.0 - 0.0882 * 1.030 = 0.909 kg, well above the 0.5 kg the pump can
  # make it heavy (m_b_max), so a vehicle whose pump died full heavy still rises (0.41 kg light).
  # It is part of the hull while attached: inside hull.mass (8.5 kg) and displaced_mass. Its
  # 7 cm below the CB is roll and pitch stiffness that leaves with it (0.69 of 4.22 N m/rad).
  mass: {value: 1.0, unit: kg}
  position: {value: [0.0, 0.0, 0.07], unit: m}
  volume: {value: 88.2, unit: cc}

ballast:
  # ASSUMED: the tank sits 0.1 m ahead of the CB, so taking in water (m_b > 0) also pitches the
  # nose down, like the moving mass moving forward.
  position: {value: [0.10, 0.0, 0.0], unit: m}
  # PAPER: Section 5 switches m_b between 0.5 and -0.5 kg (m_b is relative to the neutral fill).
  m_b_min: {value: -0.5, unit: kg}
  m_b_max: {value: 0.5, unit: kg}
  # ASSUMED: a 50 cc/s pump at the surface, half that at the 100 m operating depth (PAPER: Table 1
  # operating depth 100 m); 1 kg span in ~20 s, inside Section 5's 30 s period.
  rate_surface: {value: 0.05, unit: kg/s}
  rate_at_max_depth: {value: 0.025, unit: kg/s}
  max_depth: {value: 100.0, unit: m}
  gain: {value: 1.0, unit: 1/s}        # ASSUMED: volume loop of the pump
  deadband: {value: 0.001, unit: kg}   # ASSUMED: 1 cc

rudder:
  limit: {value: 30.0, unit: deg}       # ASSUMED: mechanical stop (Section 5 uses +-20 deg)
  rate_max: {value: 20.0, unit: deg/s}  # ASSUMED: hobby-servo class actuator
  gain: {value: 5.0, unit: 1/s}         # ASSUMED
  deadband: {value: 0.2, unit: deg}     # ASSUMED

added_mass:
  # PAPER: Table 3, with its translational Y and Z exchanged (docs/identification.md, "Reproducing
  # Table 3"): eq. 19 puts the finned strips m_af into "Y_vdot" and M_qdot, but a strip carrying the
  # horizontal wings resists heave w and pitch q, not sway. The paper's axes are SolidWorks' (Y up), so
  # its Y_vdot (-60.50, hull + wings) is our heave Z_wdot and its Z_wdot (-22.50, hull only) our sway
  # Y_vdot. Checks: strip theory of Table 2's bare hull gives -22.6 kg in both cross directions, and
  # glider-ident added-mass --convention physical reproduces the exchanged pair. K_pdot, M_qdot (hull +
  # wings) and N_rdot (hull only) keep their meaning. Section 4 says "All measurements are made based
  # on the center of buoyancy", so the values are taken as about the CB (eq. 19 integrates from the
  # nose; moved from a mid-length CB with the parallel-axis rule they would stay negative too).
  reference: centre_of_buoyancy
  nose_to_cb: {value: 0.45, unit: m}   # ASSUMED: CB at mid-length (used only with reference: nose)
  X_udot: {value: -0.7738890384, unit: kg}
  Y_vdot: {value: -22.49920646, unit: kg}   # PAPER: Table 3's Z_wdot (see above)
  Z_wdot: {value: -60.49746284, unit: kg}   # PAPER: Table 3's Y_vdot (see above)
  K_pdot: {value: -0.8306898369, unit: kg m^2/rad}
  M_qdot: {value: -15.85575167, unit: kg m^2/rad}
  N_rdot: {value: -7.843744090, unit: kg m^2/rad}

hydro:
  # PAPER: Table 4, at V = 0.5 m/s (SolidWorks Flow Simulation), as published.
  K_D0: {value: 5.04, unit: kg/m}
  # PAPER: K_D is NEGATIVE as published: the drag K_D0 + K_D alpha^2 falls with |alpha| and would
  # become a thrust beyond |alpha| = sqrt(5.04 / 4.2863) = 1.08 rad (62 deg); drag_coefficient_floor
  # below stops it at zero drag there.
  K_D: {value: -4.2863, unit: kg/m/rad^2}
  K_beta: {value: -42.3403, unit: kg/m/rad}
  K_L0: {value: 0.7, unit: kg/m}
  K_alpha: {value: 95.3556, unit: kg/m/rad}
  K_MR: {value: -16.7381, unit: kg/rad}
  K_p: {value: -174.3244, unit: kg s/rad}
  K_M0: {value: 0.392, unit: kg}
  K_M: {value: -40.2293, unit: kg/rad}
  K_q: {value: -117.804, unit: kg s/rad}
  K_MY: {value: 20.794, unit: kg/rad}
  K_r: {value: -41.2834, unit: kg s/rad}
  # ASSUMED (Table 4 has no rudder terms): a 0.01 m^2 tail rudder (10 cm x 10 cm, aspect ratio 1,
  # Helmbold's lift slope 2 pi AR / (2 + sqrt(AR^2 + 4)) = 1.48 /rad): side force
  # 1/2 rho A C_La = 7.62 kg/m/rad per V^2, towards port for delta_r > 0. It acts at its quarter
  # chord 0.57 m aft of the CB: Table 2's profile (from which Table 3 was computed) is 1.067 m long
  # with its volume centroid 0.521 m behind the nose, so the tail ends 0.546 m aft of the CB and a
  # rudder hinged there has its quarter chord 0.025 m further aft. Yaw moment 0.57 * 7.62 =
  # 4.34 kg/rad per V^2, positive (turns to starboard). The arm matters: Table 4's lateral neutral
  # point K_MY / |K_beta| = 0.491 m aft is close behind it, and a rudder force at 0.50 m barely turns
  # the vehicle. FIT (tools/sim/fit_paper_scenario.py): of 0.01, 0.015, 0.02 m^2, 0.01 m^2 fits best.
  K_SF_delta: {value: -7.622, unit: kg/m/rad}
  K_N_delta: {value: 4.34454, unit: kg/rad}
  # ASSUMED: no negative drag (see K_D).
  drag_coefficient_floor: {value: 0.0, unit: kg/m}
  # ASSUMED: eq. 21-22 exactly up to 30 deg of attack/sideslip, tapered to 0 at 90 deg beyond
  # (the linear fits are not extrapolated to flow from the side or from behind).
  angle_linear_limit: {value: 30.0, unit: deg}
  # PAPER (section 4.2): Table 4 comes from steady SolidWorks Flow Simulation runs of the hull held
  # at fixed alpha, beta. Such a run measures the whole moment on the hull, the potential-flow (Munk)
  # part included, so the plant must not add (M_f v) x v of eq. 11 on top: true cancels it in the
  # hydrodynamic moment (model/hydrodynamics.h). Without it the Munk yaw moment
  # (M_11 - M_22) u v = -59.7 u v beats K_MY = 20.8 and the straight glide is directionally unstable.
  static_moments_include_munk: true
  # CHOICE: the literature's form (the whole eq. 22 vector rotated by R_BW, model/hydrodynamics.h).
  # The paper writes eq. 22 as one flow-frame vector M_hydro and runs "the Graver model in Simulink"
  # (Section 5), which rotates all of it; Table 4's K_p, K_q, K_r are in that equation and were not
  # measured as body-axis rate derivatives (steady CFD runs cannot give them). Beyond the 30 deg
  # linear limit the damping turns only with the tapered angles, so flow from behind is damped.
  # With `body` Section 5's run differs by 7 m in x and 11-14 deg of heading (docs/simulation.md).
  rate_damping_frame: flow
