# A target at 14 ft: beyond every default sensor's range (2.5 m = 8.2 ft plus stand-off), from the
# surface and from the floor of the deepest top slice the rules allow (3 ft), so the scans find
# nothing and the rules give up: not_found. The site is 16 ft deep to hold it.
name: too_deep
units: ft
site: {length_x: 5, width_y: 5, depth: 16}
objects:
  - name: deep_main
    role: target
    material: steel
    two_point: {from: [0, 2.5, 14], to: [5, 2.5, 14], section: [4 in, 4 in]}
    map: {uncertainty: 6 in}
