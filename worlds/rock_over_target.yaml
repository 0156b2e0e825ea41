# Several obstructions; a rock (face representation) sits over the middle of the target, about
# 3 in above its top. faces give min/max x, y and depth (positive down).
name: rock_over_target
units: ft
site: {length_x: 6, width_y: 5, depth: 5}
objects:
  - name: gas_main
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [0, 2.5, 4], to: [6, 2.5, 4], section: [4 in, 4 in]}   # top at 3 ft 10 in
    map: {uncertainty: 3 in}
  - name: boulder
    role: obstruction
    material: rock
    faces: {min_x: 2, max_x: 3.5, min_y: 2, max_y: 3.25, min_depth: 2.75, max_depth: 3.5}
  - name: power_cable
    role: obstruction
    material: cable
    two_point: {from: [1, 0, 1.5], to: [1, 5, 1.5], section: [2 in, 2 in]}
    map: {uncertainty: 6 in}
  - name: sewer
    role: obstruction
    material: clay_tile
    two_point: {from: [0, 0.75, 2.5], to: [6, 0.75, 2.5], section: [8 in, 8 in]}
