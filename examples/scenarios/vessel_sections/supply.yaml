# Sections the supply vessel of config/vessels/supply.yaml needs for wind and wave loads
# (proposed for the catalogue file; until it has them, the closed-loop tests append these).
wind:
  # MSS's offshore supply vessel example for Blendermann (1994), class 11; the areas are
  # MSS's illustrative ones (../shared/data/fossen/README.md), not a surveyed vessel.
  frontal_area_m2: 350.0
  lateral_area_m2: 1100.0
  length_overall_m: 82.8
  lateral_centroid_height_m: 7.0
  lateral_centroid_x_m: 2.5
  coefficients:
    model: blendermann
    vessel_class: offshore_supply_vessel
waves:
  # Fossen's MSS table (ShipX/Veres), Fossen axes, SI; shipped in config/raos/.
  format: mss_json
  file: ../raos/supply_mss_vessel.json
