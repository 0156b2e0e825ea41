# A plastic gas main: the magnetometer (ferrous only) cannot see it; radar still does
# (4 in section >= 0.03 x ~1 m range). A steel line above is seen by both.
name: plastic_target
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
objects:
  - name: plastic_main
    role: target
    material: plastic
    carries_gas: true
    two_point: {from: [0, 2.5, 3], to: [5, 2.5, 3], section: [4 in, 4 in]}
    map: {uncertainty: 4 in}
  - name: steel_water
    role: obstruction
    material: steel
    two_point: {from: [3, 0, 1.5], to: [3, 5, 1.5], section: [2 in, 2 in]}
