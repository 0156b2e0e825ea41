"""REX Monitor/Controller: a py_trees supervisor for a robotic excavator (Fenves, Baker, Balash 1985)."""

__version__ = "0.1.0"
