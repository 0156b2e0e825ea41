# Issue 24: a 7 ft site (random world, seed 41, `rex new-world --seed 41 --site-ft 5 5 7`) whose
# target, 5 ft down, the air knife reaches only if the top of the hole is benched for the flange.
name: deep_flange
units: in
site: {length_x: 60, width_y: 60, depth: 84}
objects:
  - name: target
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [0, 20, 64], to: [60, 20, 64], section: [8, 8]}
    map: {uncertainty: 5 in}
  - name: obstruction_1
    role: obstruction
    material: cable
    two_point: {from: [0, 34, 24], to: [60, 34, 24], section: [8, 8]}
  - name: obstruction_2
    role: obstruction
    material: rock
    faces: {min_x: 25, max_x: 42, min_y: 43, max_y: 54, min_depth: 44, max_depth: 52}
