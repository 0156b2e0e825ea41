"""Operator control and safety (paper 2.3.2): guards, the site's monitoring sensors, faults."""
