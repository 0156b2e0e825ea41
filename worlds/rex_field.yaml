# The REX field case (paper section 1): a 3 ft x 4 ft opening, 4 ft deep; the field goal is to dig
# it in 30 minutes. The field target is "at about 4 ft"; its axis is put at 3.5 ft here so the 4 in
# pipe (bottom at 3 ft 8 in) fits inside the 4 ft site with 4 in of soil below it. It runs along y
# 2 ft from the truck's edge, so a 1 ft auger fits beside it with its 6 in tolerance; a telephone
# cable crosses above it at 2.5 ft, on the utility map.
name: rex_field
units: ft
site: {length_x: 3, width_y: 4, depth: 4}
truck: {x: -0.9 m, y: 2, yaw: 0 deg}
objects:
  - name: gas_service
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [2, 0, 3.5], to: [2, 4, 3.5], section: [4 in, 4 in]}   # along y
    map: {uncertainty: 3 in}
  - name: phone_cable
    role: obstruction
    material: cable
    two_point: {from: [0, 2, 2.5], to: [3, 2, 2.5], section: [2 in, 2 in]}
    map: {uncertainty: 3 in}
# faults: [person@120s-180s]   # uncomment to inject a person in the danger zone for a minute
