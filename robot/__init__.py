"""REX machine layer: URDF, kinematics, IK, clearance, timing, motion (never imports rex_bt)."""
