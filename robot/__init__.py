"""REX machine layer: URDF, kinematics, IK, clearance, timing and motion. Imports nothing from rex_bt."""
