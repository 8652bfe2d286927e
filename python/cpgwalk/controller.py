"""The paper's closed loop as an object, for any simulator or robot.

:class:`Controller` is the Rust controller that cpgwalk's own episode runs: each :meth:`Controller.step`
reads the eight sole forces (N), runs the feedback pathways (eqs. 9-14), the Matsuoka network (eqs. 1-3)
for one control period, the pattern generator (eqs. 4-8) and the leg IK, and returns the 12 servo
targets (rad). Driving a :class:`~cpgwalk.Simulation` with it reproduces :func:`cpgwalk.walk` bit for bit::

    sim = cpgwalk.Simulation(stand_height=params.zc_m)  # the episode stands at the gait's Zc
    sim.reset(seed)
    ctl = cpgwalk.Controller(params)
    ctl.reset(seed)
    forces = sim.sole_forces()
    for _ in range(n_ticks):
        forces = sim.step(ctl.step(forces, time=sim.time)).sole_forces

On another simulator or a robot, pass its sole forces in the same layout: ``(2, 4)``, feet (left, right) x
the four corners of ``Model.sensor_names``, each the normal force on one sensor, N.
"""

from __future__ import annotations

from . import _core

__all__ = ["Controller"]

Controller = _core.Controller
