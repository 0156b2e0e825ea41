"""Write `rex_arm.urdf`: the REX truck-mounted arm and its three tools (run by hand after edits).

Dimensions are those of a small hydraulic knuckle-boom arm (about 5 m reach, 0.6 t moving mass);
inertias follow from the primitive shapes and masses, so they stay consistent when a size changes.

Frames: the root link `site` is the site frame (z up); the fixed joint `site_to_base` carries the
truck placement (RexArm.load rewrites its origin). Every moving link extends along its local +x; the
three tools hang off `flange` side by side as fixed children, and the tool frames `<tool>_tcp` have
their local +z along the tool's working direction. Only the mounted tool's geometry is checked.
"""

from __future__ import annotations

from pathlib import Path

HALF_PI = 1.5707963267948966
Limit = tuple[float, float, float, float]  # lower, upper [rad or m], velocity, effort
# name, type, parent, child, origin xyz [m], axis, limit: the seven joints, slew to tool roll
# (the bed top is 1.1 m above the ground)
ARM_JOINTS: tuple[tuple[str, str, str, str, tuple[float, float, float], str, Limit], ...] = (
    ("slew", "revolute", "base_link", "turret", (0, 0, 1.1), "0 0 1",
     (-3.05, 3.05, 0.6, 30000.0)),
    ("boom_lift", "revolute", "turret", "boom", (0.25, 0, 0.5), "0 -1 0",
     (-0.6, 1.4, 0.4, 60000.0)),
    ("stick_fold", "revolute", "boom", "stick", (2.2, 0, 0), "0 1 0", (0.1, 2.95, 0.5, 30000.0)),
    ("telescope_extend", "prismatic", "stick", "telescope", (0.2, 0, 0), "1 0 0",
     (0.0, 1.2, 0.3, 20000.0)),
    ("wrist_pitch", "revolute", "telescope", "wrist_pitch_link", (1.3, 0, 0), "0 1 0",
     (-2.6, 2.6, 1.0, 4000.0)),
    ("wrist_yaw", "revolute", "wrist_pitch_link", "wrist_yaw_link", (0.12, 0, 0), "0 0 1",
     (-2.9, 2.9, 1.0, 3000.0)),
    ("tool_roll", "revolute", "wrist_yaw_link", "flange", (0.12, 0, 0), "1 0 0",
     (-3.1, 3.1, 1.5, 1500.0)),
)


def _box_inertia(m: float, sx: float, sy: float, sz: float) -> tuple[float, float, float]:
    return (m * (sy**2 + sz**2) / 12, m * (sx**2 + sz**2) / 12, m * (sx**2 + sy**2) / 12)


def _cyl_x_inertia(m: float, r: float, length: float) -> tuple[float, float, float]:
    """Inertia of a cylinder whose axis is the link's x axis."""
    side = m * (3 * r**2 + length**2) / 12
    return (m * r**2 / 2, side, side)


def _inertial(
    m: float, xyz: tuple[float, float, float], inertia: tuple[float, float, float]
) -> str:
    ixx, iyy, izz = inertia
    return (
        f'    <inertial><origin xyz="{xyz[0]:.4f} {xyz[1]:.4f} {xyz[2]:.4f}"/><mass value="{m}"/>'
        f'<inertia ixx="{ixx:.4f}" ixy="0" ixz="0" iyy="{iyy:.4f}" iyz="0" izz="{izz:.4f}"/>'
        "</inertial>\n"
    )


def _shape(kind: str, xyz: tuple[float, float, float], rpy: str, geom: str, colour: str) -> str:
    origin = f'<origin xyz="{xyz[0]:.4f} {xyz[1]:.4f} {xyz[2]:.4f}" rpy="{rpy}"/>'
    vis = f'    <visual>{origin}<geometry>{geom}</geometry><material name="{colour}"/></visual>\n'
    col = f"    <collision>{origin}<geometry>{geom}</geometry></collision>\n"
    return vis + col if kind == "both" else col


def box_link(
    name: str,
    m: float,
    size: tuple[float, float, float],
    centre: tuple[float, float, float],
    colour: str,
) -> str:
    """Return a link whose geometry is one box."""
    geom = f'<box size="{size[0]} {size[1]} {size[2]}"/>'
    return (
        f'  <link name="{name}">\n'
        + _inertial(m, centre, _box_inertia(m, *size))
        + _shape("both", centre, "0 0 0", geom, colour)
        + "  </link>\n"
    )


def cyl_x_link(name: str, m: float, r: float, length: float, x0: float, colour: str) -> str:
    """Return a link whose geometry is one cylinder along local x starting at x0."""
    centre = (x0 + length / 2, 0.0, 0.0)
    geom = f'<cylinder radius="{r}" length="{length}"/>'
    return (
        f'  <link name="{name}">\n'
        + _inertial(m, centre, _cyl_x_inertia(m, r, length))
        + _shape("both", centre, f"0 {HALF_PI} 0", geom, colour)
        + "  </link>\n"
    )


def cyl_z_link(name: str, m: float, r: float, length: float) -> str:
    """Return a link whose geometry is one upright cylinder standing on the link origin."""
    centre = (0.0, 0.0, length / 2)
    geom = f'<cylinder radius="{r}" length="{length}"/>'
    axial, side, _ = _cyl_x_inertia(m, r, length)
    return (
        f'  <link name="{name}">\n'
        + _inertial(m, centre, (side, side, axial))
        + _shape("both", centre, "0 0 0", geom, "yellow")
        + "  </link>\n"
    )


def joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz: tuple[float, float, float],
    axis: str = "",
    limit: Limit | None = None,
    rpy: str = "0 0 0",
) -> str:
    """Return a URDF joint; limit = (lower, upper, velocity, effort)."""
    out = (
        f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy}"/>'
    )
    if axis:
        out += f'<axis xyz="{axis}"/>'
    if limit:
        lo, hi, vel, eff = limit
        out += f'<limit lower="{lo}" upper="{hi}" velocity="{vel}" effort="{eff}"/>'
    return out + "</joint>\n"


def tcp(tool: str, x: float) -> str:
    """Return the tool frame: origin at the cutting point / sensor centre, +z = working axis."""
    return f'  <link name="{tool}_tcp"/>\n' + joint(
        f"{tool}_tcp_joint", "fixed", tool, f"{tool}_tcp", (x, 0, 0), rpy=f"0 {HALF_PI} 0"
    )


def tool_parts(tool: str, bracket: str, part: str, part_link: str, tcp_x: float) -> list[str]:
    """A tool's bracket and working part (links), their fixed joints, and its tool frame."""
    return [bracket, part_link, joint(f"{tool}_mount", "fixed", "flange", tool, (0, 0, 0)),
            joint(f"{part}_joint", "fixed", tool, part, (0, 0, 0)), tcp(tool, tcp_x)]


def build() -> str:
    """Return the whole URDF as a string."""
    parts = ['<?xml version="1.0"?>\n<robot name="rex_arm">\n']
    for name, rgba in [
        ("grey", "0.4 0.4 0.4 1"),
        ("yellow", "0.9 0.7 0.1 1"),
        ("steel", "0.7 0.7 0.75 1"),
        ("blue", "0.2 0.3 0.8 1"),
        ("red", "0.8 0.2 0.2 1"),
    ]:
        parts.append(f'  <material name="{name}"><color rgba="{rgba}"/></material>\n')
    parts.append('  <link name="site"/>\n')
    parts.append(joint("site_to_base", "fixed", "site", "base_link", (0, 0, 0)))
    # Truck chassis and bed behind the slew axis; the front bumper is 0.5 m ahead of it.
    parts.append(box_link("base_link", 6000.0, (5.0, 2.2, 0.8), (-2.0, 0.0, 0.7), "grey"))
    parts.append(box_link("tool_rack", 150.0, (0.9, 0.5, 0.6), (-1.6, 0.75, 1.4), "grey"))
    parts.append(joint("rack_joint", "fixed", "base_link", "tool_rack", (0, 0, 0)))
    # The moving chain, base to flange: each link, then the joint that carries it (`ARM_JOINTS`).
    links = [
        cyl_z_link("turret", 400.0, 0.4, 0.5),  # slew turret on the bed; shoulder 1.6 m up
        box_link("boom", 350.0, (2.2, 0.25, 0.3), (1.1, 0.0, 0.0), "yellow"),
        box_link("stick", 180.0, (1.5, 0.2, 0.22), (0.75, 0.0, 0.0), "yellow"),
        box_link("telescope", 90.0, (1.3, 0.12, 0.12), (0.65, 0.0, 0.0), "steel"),
        box_link("wrist_pitch_link", 30.0, (0.12, 0.16, 0.16), (0.06, 0.0, 0.0), "blue"),
        box_link("wrist_yaw_link", 25.0, (0.12, 0.15, 0.15), (0.06, 0.0, 0.0), "blue"),
        cyl_x_link("flange", 15.0, 0.09, 0.06, 0.0, "blue"),
    ]
    for link, (name, kind, parent, child, xyz, axis, limit) in zip(links, ARM_JOINTS,
                                                                   strict=True):
        parts.append(link)
        parts.append(joint(name, kind, parent, child, xyz, axis, limit))
    # Each tool: its bracket on the flange, its working part, and its tool frame (`tool_parts`).
    # Scanner: a 0.35 m bracket and a flat 0.6 x 0.6 m sensor array facing along the tool axis.
    parts += tool_parts("scanner", cyl_x_link("scanner", 20.0, 0.04, 0.35, 0.06, "red"),
                        "scanner_head",
                        box_link("scanner_head", 25.0, (0.08, 0.6, 0.6), (0.45, 0.0, 0.0), "red"),
                        0.49)
    # Primary: auger, 0.55 m shank, 0.3 m-diameter flights over the last 0.3 m (the cutting zone).
    parts += tool_parts("primary", cyl_x_link("primary", 40.0, 0.05, 0.55, 0.06, "steel"),
                        "primary_cutter",
                        cyl_x_link("primary_cutter", 35.0, 0.15, 0.3, 0.61, "steel"), 0.91)
    # Secondary: a 60 in (1.5 m) air-knife lance, nozzle at 1.56 m; the jet cuts 0.1 m ahead of it.
    # The lance is longer than the site is deep, so the flange and wrist stay above ground when
    # it works straight down next to a wall of the hole.
    parts += tool_parts("secondary", cyl_x_link("secondary", 18.0, 0.03, 1.5, 0.06, "steel"),
                        "secondary_cutter",
                        cyl_x_link("secondary_cutter", 0.001, 0.05, 0.12, 1.56, "red"), 1.66)
    # Vacuum excavator (optional, robot/tools/registry.py): a 1.5 m suction tube 7 in across, its
    # 8 in nozzle over the last 0.15 m; the lance inside cuts 0.1 m beyond the tube's mouth.
    parts += tool_parts("vacuum", cyl_x_link("vacuum", 30.0, 0.0889, 1.5, 0.06, "yellow"),
                        "vacuum_cutter",
                        cyl_x_link("vacuum_cutter", 0.001, 0.1016, 0.15, 1.56, "yellow"), 1.66)
    parts.append("</robot>\n")
    return "".join(parts)


if __name__ == "__main__":
    out = Path(__file__).with_name("rex_arm.urdf")
    out.write_text(build())
    print(f"wrote {out}")
