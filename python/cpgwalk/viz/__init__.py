"""Rerun logging of walking episodes and optimizations (the ``viz`` extra: ``pip install 'cpgwalk[viz]'``).

rerun-sdk is imported inside the functions, so ``import cpgwalk.viz`` works without it and only logging needs it.

Typical use::

    import cpgwalk
    from cpgwalk import viz

    rollout = cpgwalk.walk(cpgwalk.WalkParams.preset("walk"))
    rec = rerun.RecordingStream("cpgwalk_walk")
    rec.save("walk.rrd", default_blueprint=viz.make_blueprint())
    viz.log_rollout(rollout, rec)
"""

from .blueprint import make_blueprint, make_optimization_blueprint
from .entities import TIMELINE
from .model_shapes import ModelShapes, SoleSensors, VisualShape, load_model_shapes, parse_model_shapes
from .optimization_log import GENERATION_TIMELINE, log_optimization
from .perturbation_log import log_pushes, log_terrain
from .rollout_log import log_rollout, measured_pattern
from .sink import add_sink_args, check_sink_args, close_sink, open_sink, sink_description

__all__ = [
    "GENERATION_TIMELINE",
    "TIMELINE",
    "ModelShapes",
    "SoleSensors",
    "VisualShape",
    "add_sink_args",
    "check_sink_args",
    "close_sink",
    "load_model_shapes",
    "log_optimization",
    "log_pushes",
    "log_rollout",
    "log_terrain",
    "make_blueprint",
    "make_optimization_blueprint",
    "measured_pattern",
    "open_sink",
    "parse_model_shapes",
    "sink_description",
]
