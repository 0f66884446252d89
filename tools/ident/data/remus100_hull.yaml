# REMUS 100 hull for added-mass strip theory (glider-ident added-mass; docs/identification.md,
# section 1.6). SI units: lengths in m, x from the (truncated) nose tip towards the tail.
# Hull: Myring's profile with the parameters Prestero (2001, "Verification of a six-degree of
# freedom simulation model for the REMUS autonomous underwater vehicle", MIT/WHOI) gives for the
# REMUS 100: n = 2, theta = 0.436 rad, d = 0.191 m, a = 0.191 m, a_offset = 0.0165 m, b = 0.654 m,
# c = 0.541 m, c_offset = 0.0368 m, so l = 1.3327 m and l_f = 0.8285 m.
# Fins: four (two rudders, two stern planes: cruciform) between 0.611 and 0.685 m aft of the CB,
# tip a_fin = 0.131 m from the axis, as in the public re-implementation of Prestero's integrals
# (github.com/ArizaWilmerUTAS/Semiempirical-coefficients-for-underwater-vehicles,
# AddedMassCalculatorRemus.m: "afin = 0.131 corrected from Prestero", x_f = -0.611 .. -0.685 m).
# CB 0.611 m behind the nose (Prestero's x_cb; the volume centroid of this profile is 0.606 m).
# X_udot: Lamb's k1 of the l/d spheroid (no alpha_f given): Prestero takes his from Blevins.
rho: 1030.0
x_cb: 0.611
hull:
  shape: myring
  nose_length: 0.191
  nose_offset: 0.0165
  mid_length: 0.654
  tail_length: 0.541
  tail_offset: 0.0368
  n: 2.0
  tail_angle: 0.436      # rad
  diameter: 0.191
fins:
  - name: tail_fins
    orientation: cruciform   # rudders and stern planes: sway/yaw and heave/pitch
    a_fin: 0.131
    x_leading_edge: 1.222    # 0.611 + 0.611
    chord: 0.074             # 0.685 - 0.611
# Prestero's added-mass table (hull and fins by strip theory, moments about the CB), as transcribed
# in the public REMUS simulations built on it (Xudot = -9.30e-1, Yvdot = Zwdot = -3.55e1,
# Kpdot = -7.04e-2, Mqdot = Nrdot = -4.88).
reference:
  name: "Prestero 2001, REMUS 100 added mass"
  about: centre_of_buoyancy
  fin_convention: physical
  X_udot: -0.930
  Y_vdot: -35.5
  Z_wdot: -35.5
  K_pdot: -0.0704
  M_qdot: -4.88
  N_rdot: -4.88
