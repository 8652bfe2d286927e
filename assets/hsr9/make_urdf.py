"""Writes hsr9.urdf, the HSR-IX-like humanoid, from the numbers below (run: python assets/hsr9/make_urdf.py).

Every geometric and mass number of the model is assumed (no public source gives HSR-IX's): the leg geometry
and servo numbers follow ROBOTIS OP3 (see /README "The simulated robot"), the masses are an OP3-like split
of a 3.85 kg robot. Inertias are those of the solid box / sphere each link is drawn as, about its centre:
box Ixx = m (dy^2 + dz^2) / 12 (and cyclic), sphere I = 2 m r^2 / 5. The URDF is the model: edit the numbers
here and regenerate, so that the inertias stay consistent with the shapes.
"""

from __future__ import annotations

import math
from pathlib import Path

HIP_Y = 0.035  # hip axes meet at (0, +-HIP_Y, 0) of the pelvis frame [OP3]
THIGH = 0.110  # hip pitch to knee [OP3]
SHANK = 0.110  # knee to ankle pitch [OP3]
ANKLE_TO_SOLE = 0.0305  # ankle axes to sole plane [OP3]
SOLE = (0.127, 0.080)  # sole length x width [OP3]
SOLE_AHEAD = 0.024  # sole centre ahead of the ankle axis [OP3]
# Sole centre outward of the ankle axis, 20 mm: OP3's own 12.5 mm (its foot boxes in MuJoCo Menagerie's op3.xml)
# plus the 7.5 mm each foot of a walking OP3 is set outward of its hip (op3_walking_module y_offset 0.015 m, half
# per foot), for which the paper's pattern has no term. 30 mm between the soles (a walking OP3: 32 mm): the roll
# servos give way under load (the stance hip sags about 0.06 rad in single support, 1.3 N m on kp 21.1 N m/rad)
# and the feet end up 12-20 mm closer than commanded (README "Foot clearance"); with 7.5 mm (5 mm between the
# soles) they pressed on each other.
SOLE_OUT = 0.0125 + 0.015 / 2
FSR_R = 0.004  # sensor sphere radius (assumed)
FOOT_GAP = 0.004  # the foot box ends this far above the sole plane: only the sensor spheres touch level ground

DEG = math.pi / 180.0
# (name, axis, lower, upper) [OP3 joint ranges]; effort = stall torque 4.1 N m, velocity = 46 rpm [XM430-W350]
EFFORT = 4.1
VELOCITY = 46.0 * 2.0 * math.pi / 60.0
LEG_JOINTS = [
    ("hip_yaw", "0 0 1", -81 * DEG, 81 * DEG),
    ("hip_roll", "1 0 0", -54 * DEG, 54 * DEG),
    ("hip_pitch", "0 1 0", -72 * DEG, 72 * DEG),
    ("knee", "0 1 0", 0.0, 126 * DEG),
    ("ankle_pitch", "0 1 0", -81 * DEG, 81 * DEG),
    ("ankle_roll", "1 0 0", -81 * DEG, 81 * DEG),
]


def box_inertia(m: float, size: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, z = size
    return (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0)


def fmt(v: float) -> str:
    s = f"{v:.7g}"
    return "0" if s in ("-0", "0") else s


def vec(*v: float) -> str:
    return " ".join(fmt(x) for x in v)


def inertial(m: float, com: tuple[float, float, float], inertia: tuple[float, float, float]) -> str:
    ixx, iyy, izz = inertia
    return (
        f'    <inertial>\n      <origin xyz="{vec(*com)}" rpy="0 0 0"/>\n      <mass value="{fmt(m)}"/>\n'
        f'      <inertia ixx="{fmt(ixx)}" ixy="0" ixz="0" iyy="{fmt(iyy)}" iyz="0" izz="{fmt(izz)}"/>\n'
        "    </inertial>\n"
    )


def box_link(name: str, m: float, centre: tuple[float, float, float], size: tuple[float, float, float],
             collide: bool = True, extra: str = "") -> str:
    geom = f'<box size="{vec(*size)}"/>'
    out = f'  <link name="{name}">\n' + inertial(m, centre, box_inertia(m, size))
    out += f'    <visual>\n      <origin xyz="{vec(*centre)}"/>\n      <geometry>{geom}</geometry>\n    </visual>\n'
    if collide:
        out += (
            f'    <collision name="{name}_box">\n      <origin xyz="{vec(*centre)}"/>\n'
            f"      <geometry>{geom}</geometry>\n    </collision>\n"
        )
    return out + extra + "  </link>\n"


def joint(name: str, kind: str, parent: str, child: str, xyz: tuple[float, float, float], axis: str = "",
          lower: float = 0.0, upper: float = 0.0) -> str:
    out = f'  <joint name="{name}" type="{kind}">\n    <origin xyz="{vec(*xyz)}" rpy="0 0 0"/>\n'
    out += f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    if kind == "revolute":
        out += f'    <axis xyz="{axis}"/>\n'
        out += (
            f'    <limit lower="{fmt(lower)}" upper="{fmt(upper)}" effort="{fmt(EFFORT)}" '
            f'velocity="{fmt(VELOCITY)}"/>\n'
        )
    return out + "  </joint>\n"


def leg(side: str) -> str:
    s = 1.0 if side == "l" else -1.0
    p = side + "_"
    out = ""
    # (link, mass, centre, size, collides with the ground / the other leg)
    links = [
        ("hip_yaw_link", 0.06, (0.0, 0.0, 0.012), (0.030, 0.030, 0.024), False),
        ("hip_roll_link", 0.17, (0.0, 0.0, -0.005), (0.050, 0.045, 0.045), False),
        ("thigh", 0.14, (0.0, 0.0, -THIGH / 2), (0.040, 0.045, 0.070), True),
        ("shank", 0.12, (0.0, 0.0, -SHANK / 2), (0.040, 0.045, 0.070), True),
        ("ankle_pitch_link", 0.11, (0.0, 0.0, 0.0), (0.045, 0.045, 0.030), False),
    ]
    for name, m, c, size, col in links:
        out += box_link(p + name, m, c, size, collide=col)
    # Foot: a sole plate drawn as a box, four sensor spheres at the sole corners whose lowest points
    # are the sole plane (ANKLE_TO_SOLE below the ankle axes).
    fx, fy = SOLE
    cx, cy = SOLE_AHEAD, s * SOLE_OUT
    box_h = 0.008
    box_c = (cx, cy, -ANKLE_TO_SOLE + FOOT_GAP + box_h / 2)
    sz = -ANKLE_TO_SOLE + FSR_R
    xs = {"f": cx + fx / 2 - FSR_R, "b": cx - fx / 2 + FSR_R}
    ys = {"l": cy + fy / 2 - FSR_R, "r": cy - fy / 2 + FSR_R}
    spheres = ""
    for corner in ("fl", "fr", "bl", "br"):
        spheres += (
            f'    <collision name="{p}fsr_{corner}">\n      <origin xyz="{vec(xs[corner[0]], ys[corner[1]], sz)}"/>\n'
            f'      <geometry><sphere radius="{fmt(FSR_R)}"/></geometry>\n    </collision>\n'
        )
    out += box_link(p + "foot", 0.10, box_c, (fx, fy, box_h), collide=True, extra=spheres)

    chain = ["torso", *[p + n for n, *_ in links], p + "foot"]
    origins = [(0.0, s * HIP_Y, 0.0), (0, 0, 0), (0, 0, 0), (0, 0, -THIGH), (0, 0, -SHANK), (0, 0, 0)]
    for i, (jname, axis, lo, hi) in enumerate(LEG_JOINTS):
        out += joint(p + jname, "revolute", chain[i], chain[i + 1], origins[i], axis, lo, hi)
    return out


def robot() -> str:
    out = '<?xml version="1.0"?>\n'
    out += "<!-- HSR-IX-like humanoid for cpgwalk. GENERATED by make_urdf.py: edit the numbers there. -->\n"
    out += "<!-- Frames: x forward, y left, z up. Pelvis (torso link) frame at the hip-centre height. -->\n"
    out += '<robot name="hsr9">\n'
    out += box_link("torso", 1.80, (0.010, 0.0, 0.100), (0.095, 0.150, 0.150))
    r = 0.040
    m_head = 0.15
    i_head = 2.0 * m_head * r * r / 5.0
    out += (
        '  <link name="head">\n' + inertial(m_head, (0.0, 0.0, 0.045), (i_head, i_head, i_head))
        + f'    <visual>\n      <origin xyz="0 0 0.045"/>\n      <geometry><sphere radius="{fmt(r)}"/></geometry>\n'
        "    </visual>\n"
        f'    <collision name="head_sphere">\n      <origin xyz="0 0 0.045"/>\n'
        f'      <geometry><sphere radius="{fmt(r)}"/></geometry>\n    </collision>\n  </link>\n'
    )
    out += joint("head_fixed", "fixed", "torso", "head", (0.010, 0.0, 0.175))
    for side, s in (("l", 1.0), ("r", -1.0)):
        out += box_link(f"{side}_arm", 0.25, (0.0, 0.0, -0.090), (0.040, 0.040, 0.200))
        out += joint(f"{side}_shoulder_fixed", "fixed", "torso", f"{side}_arm", (0.010, s * 0.100, 0.150))
    out += leg("l") + leg("r")
    return out + "</robot>\n"


if __name__ == "__main__":
    Path(__file__).with_name("hsr9.urdf").write_text(robot())
