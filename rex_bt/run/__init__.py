"""The wiring of a run: the tree, the tick loop, its events, log, results and saved state.

With the report and the campaign, the only importers of rex_bt.sim.
"""
