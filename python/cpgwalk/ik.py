"""Closed-form inverse and forward kinematics of the 6-DOF leg (Kajita et al., the ROBOTIS OP3 derivation).

Pelvis frame: origin at the centre of hip (midway between the hip joint centres), x forward, y left, z up;
metres and radians. Joint order per leg (``LEG_JOINT_NAMES``): hip_yaw, hip_roll, hip_pitch, knee,
ankle_pitch, ankle_roll; axes at the zero pose +z, +x, +y, +y, +y, +x, the same for both legs (no
mirroring). A positive angle about +y swings a link backward: knee flexion is positive, and bending the
thigh forward is a negative hip pitch. At the zero pose the legs hang straight and the feet are level: the
left ankle centre is at ``(0, hip_offset_y, -(thigh + shank))``.

The IK is purely geometric: it returns the knee-forward solution (knee in [0, pi], hip and ankle roll in
[-pi/2, pi/2], the other angles in (-pi, pi]) whatever the servo limits; compare with
``leg_joint_limits()``. Every computation runs in Rust (``cpgwalk._core``); batches release the GIL.
"""

from __future__ import annotations

from ._core import LEG_JOINT_NAMES, LegGeometry, leg_fk, leg_ik, leg_joint_limits

__all__ = ["LEG_JOINT_NAMES", "LegGeometry", "leg_fk", "leg_ik", "leg_joint_limits"]
