# Issue 29: an unmapped 4 in plastic line running parallel to the target, 5 in off its side, in
# wet clay. Plastic answers to radar only, and 30 dB/m of clay (Annan) blinds the radar beyond
# about half a metre of two-way path: the surface scan misses the line, and the keyhole's air-
# knife slit along the trench's middle never meets it (it does not cross the slit). The auger's
# trench wall runs through it. The strike-risk budget (risk.max_strike_probability) is what
# keeps the auger out of the deep, unseen part of the trench where such a line would be met.
name: parallel_plastic_wet_clay
units: in
site: {length_x: 60, width_y: 60, depth: 60}
ground: {sensing: realistic, radar_attenuation_db_per_m: 30, clutter_per_m2: 0.3}
objects:
  - name: target
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [0, 30, 42], to: [60, 30, 42], section: [6, 6]}
    map: {uncertainty: 2 in}
  - name: plastic_line
    role: obstruction
    material: plastic
    two_point: {from: [0, 38, 22], to: [60, 38, 22], section: [4, 4]}
