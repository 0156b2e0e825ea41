# Issue 23: the keyhole trench with a vacuum excavator on the truck. The rulebook
# worlds/rulebooks/keyhole_vacuum.yaml (keyhole.non_destructive_tool: vacuum) gives it the
# non-destructive work the air knife does under `keyhole`; the ground is realistic (its sensors may
# miss, report false alarms and place what they see with heavy-tailed errors).
name: vacuum_keyhole
units: ft
site: {length_x: 5, width_y: 5, depth: 5}
truck: {x: -0.9 m, y: 2.5, yaw: 0 deg}
tools:
  vacuum: {}                       # the registry's figures (robot/tools/registry.py)
ground: {sensing: realistic}
objects:
  - name: gas_main
    role: target
    material: steel
    carries_gas: true
    two_point: {from: [0, 2.5, 3.5], to: [5, 2.5, 3.5], section: [4 in, 4 in]}
    map: {uncertainty: 3 in}
  - name: water_line
    role: obstruction
    material: cast_iron
    two_point: {from: [0, 44 in, 14 in], to: [5, 44 in, 14 in], section: [4 in, 4 in]}
    map: {uncertainty: 2 in}
  - name: cable
    role: obstruction
    material: cable
    two_point: {from: [3, 0, 10 in], to: [3, 5, 10 in], section: [2 in, 2 in]}
