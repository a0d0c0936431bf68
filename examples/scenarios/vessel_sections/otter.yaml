# Sections the Otter of config/vessels/otter.yaml needs for wave loads (proposed for the
# catalogue file; until it has them, the closed-loop tests append these). No hydrodynamic
# code was run for the Otter: Froude-Krylov excitation of its two pontoons as boxes
# (src/config/rao_files.rs documents the geometry: Cw B_pont wide, Cb/Cw T deep, at LCF).
waves:
  format: froude_krylov_pontoons
  rho_kg_m3: 1025.0
  g_mps2: 9.81
  pontoons:
    - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: -0.395 }
    - { length_m: 2.0, beam_m: 0.1875, draft_m: 0.104, x_m: -0.2, y_m: 0.395 }
