"""The simulated ground: truth, soil, sensors (never imported by the tree, the rules or the planners)."""
