# A target at 12 ft: beyond every default sensor's range (2.5 m = 8.2 ft plus stand-off), so the
# scans find nothing and the rules must give up or slice down. The site is 14 ft deep to hold it.
name: too_deep
units: ft
site: {length_x: 5, width_y: 5, depth: 14}
objects:
  - name: deep_main
    role: target
    material: steel
    two_point: {from: [0, 2.5, 12], to: [5, 2.5, 12], section: [4 in, 4 in]}
    map: {uncertainty: 6 in}
