"""The run's record: what happened, as data (events and their kinds, the tally, results, the log).

Below the supervisor's layers: the tree, the safety layer and the listeners all write or read it.
"""
