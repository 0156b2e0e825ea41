"""REX Monitor/Controller: a py_trees supervisor for a robotic excavator (Fenves et al., 1985)."""

__version__ = "0.1.0"
