# The paper's example turned a quarter turn: the target runs along y, an unmapped obstruction
# crosses above it along x. Depths are positive down; bare numbers are in feet.
name: target_along_y
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
objects:
  - name: gas_main
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [2, 0, 3.5], to: [2, 5, 3.5], section: [4 in, 4 in]}
    map: {uncertainty: 3 in}
  - name: water_line
    role: obstruction
    material: cast_iron
    two_point: {from: [0, 2.5, 2], to: [5, 2.5, 2], section: [4 in, 4 in]}
