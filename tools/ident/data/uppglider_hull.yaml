# UPPGlider hull for added-mass strip theory (glider-ident added-mass; docs/identification.md).
# SI units: lengths in m, x from the nose tip towards the tail, rho in kg/m^3.
# Hull: paper Table 2 (a = 84.14 mm, b1 = 750 mm at D_b1 = 168.28 mm, b2 = 43 mm at
# D_b2 = 190.5 mm, c = 190 mm; l = 1.06714 m). The nose radius is D_b1/2 (a = D_b1/2: a hemisphere).
# ASSUMED, not in the paper: the tail's base radius (taken as D_b1/2; D_b2/2 puts Z_w 4% above
# Table 3) and the whole wing geometry (Fig. 4 gives no fin dimensions). The wing values were
# solved from Table 3's Y_v, K_p and M_q (see docs/identification.md, section 1.4).
rho: 1030.0
alpha_f: 0.047485        # eq. 15 factor the paper took from Blevins' tables (l/D between 5 and 7)
hull:
  shape: capped_cylinder   # elliptical nose, cylinder sections, elliptical tail (paper Fig. 4)
  nose: {length: 0.08414, radius: 0.08414}
  sections:
    - {length: 0.750, diameter: 0.16828}   # b1
    - {length: 0.043, diameter: 0.1905}    # b2
  tail: {length: 0.190, radius: 0.08414}
fins:
  - name: wings
    orientation: horizontal   # span along body y: the wings resist heave (w) and pitch (q)
    a_fin: 0.3038             # m, tip height from the axis (span 0.61 m); ASSUMED, solved
    x_leading_edge: 0.3799    # m from the nose; ASSUMED, solved
    chord: 0.1488             # m; ASSUMED, solved
# The table the tool compares with: paper Table 3, computed about the nose tip with eq. 19 as printed.
reference:
  name: "paper Table 3"
  about: nose
  fin_convention: paper
  X_udot: -0.7738890384
  Y_vdot: -60.49746284
  Z_wdot: -22.49920646
  K_pdot: -0.8306898369
  M_qdot: -15.85575167
  N_rdot: -7.843744090
