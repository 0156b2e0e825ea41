# The paper's example (section 3.3, Figure 3-1): a 5 ft cube of soil, a preplanned steel gas main
# along x at 4 ft depth, and an unmapped cast-iron water line across it along y at 2.5 ft depth.
# Depths are positive down, as the paper writes them; bare numbers are in feet.
name: paper_example
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
soil_resolution: 1 in
tools:                      # the paper's tools; these are also the defaults, written out here
  primary: {kind: auger, reach: [1 ft, 1 ft, 6 in], rate: 0.003 m3/s, tolerance: 6 in}
  secondary: {kind: air_knife, reach: [8 in, 8 in, 8 in], rate: 0.0005 m3/s, tolerance: 0 in}
  tool_change: 90 s
truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}   # arm base just off the origin edge, facing +x
objects:
  - name: gas_main          # "runs the length of the site in the x direction ... 3 feet in y"
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [0, 3, 4], to: [5, 3, 4], section: [4 in, 4 in]}   # axis at 4 ft depth
    map: {uncertainty: 3 in}                                             # preplanned
  - name: water_line        # "runs the length of the site in the y direction ... 2.5 feet from x"
    role: obstruction
    material: cast_iron     # ferrous, so the magnetometer (and radar) detect it
    two_point: {from: [2.5, 0, 2.5], to: [2.5, 5, 2.5], section: [4 in, 4 in]}
    # no map: not preplanned; the first scan finds it
