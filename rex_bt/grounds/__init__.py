"""Grounds other than the simulator: a recorded run's exchanges, played back (`replay.py`)."""
