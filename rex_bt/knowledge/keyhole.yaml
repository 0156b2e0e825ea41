# Keyhole (issue 12): dig the exposure trench itself, not the paper's corners and middles.
# The auger takes every part of a target-wide trench outside every known object's tolerance zone,
# in layers from the top down, as narrow as the auger; the air knife takes only what lies inside
# the zones, around and beneath what is in its way (SELP). One tool after the other, then stop.
# Change a threshold here (or in a copy passed with --rules FILE) and the planner follows.
name: keyhole
description: The exposure trench, auger outside the tolerance zones and air knife inside them.
units: in
planner: keyhole                   # the keyhole trench planner (knowledge/keyhole.py)
scan:
  scans_before_top_slice: 2        # rule 2: no target after the first scan -> scan again
  rescan_after_top_slice: true     # a top slice (only when no target is found) is rescanned
top_slice:
  min_depth_of_closest_object: 18  # rule 3, used only when no target is found
  tolerance_above_object: 6
  max_depth: 36
corners:
  order: [origin, along_target]    # not used by the keyhole planner
  clearance: 6                     # the auger keeps this far from every known object
  below_target: 4                  # not used: the trench stops at the target's bottom
  wall_margin: 2
middle:
  clearance_above_obstruction: 2   # not used by the keyhole planner
secondary:
  beyond_target: 2                 # the probe reaches this far past the target's envelope
  merge_distance: 4                # SELP step 3: obstacles closer than this are one
  trench_uncovered: true           # not used: the keyhole trench runs the target's length
tolerance_zone:
  width: 6                         # no destructive command inside this zone of a known object
keyhole:
  margin_beyond_target: 1          # the air-knife trench reaches this far past the target's faces
  zone_margin: 0.5                 # the auger keeps this much more than the zone (its arm's sag)
  probe_above_uncertainty: 1       # less sure of the target than this: an air-knife probe first
  rescan_min_gain: 1               # rescan from the trench floor only to tighten by this much
  slit: true                       # issue 13: sensors that may miss: the air knife slits first
  rescan_step: 12                  # ... and a scan from every trench floor 12 in deeper, if it fits
  probe_length: 4                  # issue 24: the air-knife probe is one knife element long
map:
  search_radius: 48                # a scan finding a mapped pipe up to 4 ft off the map moves it
  trusted_range: 36                # an empty scan counts against a record only from this close
  clear_after_empty_looks: 2       # so many empty looks, from different heights, clear a record
identity:                          # issue 28: what was uncovered must be the target
  min_confidence: 0.9              # the close view matches the work order's record this surely
  search: true                     # a mismatch: air-knife slits across the drawn line, then wider
  search_band: 24                  # the first slits reach this far each side of the drawn line
risk:                              # issue 29: the strike risk the supervisor believes
  unmapped_lines_per_m2: 0.6       # lines not where believed, per m2 (random worlds' population)
  max_strike_probability: 0.005    # per site: below a trench a line the scans missed runs through
                                   # (0.9 % in moist clay), half the 10 in 1000 target for the
                                   # model's error; the air knife cuts across first, or takes the rest
openings:                          # issue 24: an opening that fits the arm
  widen: true                      # a link grazes the hole: bench its top for it, then retry
  margin: 1                        # the bench reaches this far past the soil the link met
  max_widen: 12                    # at most this far past the opening or the site's edge
  max_depth: 36                    # only the upper part of a hole is benched
  max_benches: 6                   # benches for one command before its failure stands
  widen_shank: true                # the lance itself against a deep wall: widen the hole there
  max_per_domain: 16               # benches one operating domain may have in all, then it fails
motion:
  blend_waypoints: true            # motions pass their waypoints moving (issue 12, item 3)
  serpentine_layers: true          # issue 24: every other layer dug backwards, no crossing back
  cut_while_moving: true           # issue 24: the air knife blows along its pass as it moves
health:                            # paper 2.3.2, status monitoring: what follows a fault
  gas_alarm_ppm: 1000
  scanner_sensor: continue
  scanner: stop
  primary: secondary
  secondary: stop
