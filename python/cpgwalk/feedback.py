"""The FSR sensory feedback pathways of eqs. (9)-(14).

Each sole has four force sensors in the corner order ``front_left, front_right, back_left, back_right``
(``cpgwalk.rollout.SENSOR_CORNERS``). Per foot: front = FL + FR corners, back = BL + BR, left = FL + BL,
right = FR + BR, total = all four. Then::

    Feed1 = k1 ((FLf - FLb) - (FRf - FRb)),  Feed2 = -Feed1
    Feed3 = k2 (FL - FR),                    Feed4 = -Feed3
    Feed5 = k3 ((FLl - FLr) + (FRl - FRr)),  Feed6 = -Feed5

The function is unit-agnostic (feed = gain x force). The simulation feeds forces normalised by body weight,
so gains there are per unit body weight; they may have either sign.
"""

from __future__ import annotations

from ._core import derived_forces, feedback
from .rollout import SENSOR_CORNERS

__all__ = ["SENSOR_CORNERS", "derived_forces", "feedback"]
