"""The walking pattern generator of eqs. (4)-(8): ankle and hip-centre trajectories from the Matsuoka outputs.

::

    PLX = -AX (o1 - o2)     PLZ = Zc - AZ (o3 - o4)     PCOHY = AY (o5 - o6)   (0 with lateral=False)
    PRX =  AX (o1 - o2)     PRZ = Zc + AZ (o3 - o4)

Units: AX, AY, AZ and Zc are given in **centimetres** (the paper's amplitudes multiply raw oscillator-output
differences, which swing by about +-0.4); the trajectories are returned in **metres**. PLX/PRX: ankle ahead
of the hip centre (+); PLZ/PRZ: ankle below the hip centre (+, smaller = foot lifted); PCOHY > 0 shifts the
hip centre toward the right foot, so the ankles sit at ``y = +-hip_offset + PCOHY`` in the pelvis frame.
With the paper's weights the hip moves over the stance foot while the other foot is lifted.

Presets (``GAIT_PRESETS``, ``PatternGenerator.preset``) hold the paper's values (sections 3.1, 3.2, 3.4).
The paper gives no Zc and no AY for 3.1/3.2: Zc = 20 cm (91% of the 0.22 m leg) and AY = 3 cm (the value
of 3.4). ``PatternGenerator()`` is the section-3.1 set.
"""

from __future__ import annotations

from ._core import COMMANDED_COLUMNS, GAIT_PRESETS, GaitPreset, GaitTrajectory, PatternGenerator

__all__ = ["COMMANDED_COLUMNS", "GAIT_PRESETS", "GaitPreset", "GaitTrajectory", "PatternGenerator"]
