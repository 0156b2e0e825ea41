# The REX field case: a 3 ft x 4 ft opening, 4 ft deep (the field goal is to dig it in 30 min).
# The field target is "at about 4 ft"; its axis is put at 3.5 ft here so the 4 in pipe (bottom at
# 3 ft 8 in) fits inside the 4 ft site depth with 4 in of soil below it for the excavators.
name: rex_field
units: ft
site: {length_x: 3, width_y: 4, depth: 4}
truck: {x: -0.9 m, y: 2, yaw: 0 deg}
objects:
  - name: gas_service
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [1.5, 0, 3.5], to: [1.5, 4, 3.5], section: [4 in, 4 in]}   # along y
    map: {uncertainty: 3 in}
  - name: phone_cable       # a shallow cable crossing above, on the map
    role: obstruction
    material: cable
    two_point: {from: [0, 1.25, 1.5], to: [3, 1.25, 1.5], section: [1 in, 1 in]}
    map: {uncertainty: 6 in}
# faults: [person@120s-180s]   # uncomment to inject a person in the danger zone for a minute
