"""The ``viz`` benchmark (``cpgwalk bench viz``): the time to log a walking episode to Rerun against the time
it took to simulate it.

Issue 5's target: logging a 15-step episode costs under 10 % of its simulation. Logging here is everything
:func:`cpgwalk.viz.log_rollout` does (model file parsed, all entities sent in columns) plus closing the file
sink (the recording encoded and written). Medians over ``repeat`` runs, after one warm-up run.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ..exceptions import InvalidParameterError
from ..sim import _params

#: The issue's target for log time / simulation time.
TARGET_RATIO = 0.10


@dataclass(frozen=True)
class VizBench:
    """One benchmark's numbers (wall times are medians over the repeats, s).

    Attributes:
        preset: the gait's preset name.
        steps_requested: the episode's step limit.
        steps: steps taken.
        end_reason: why the episode ended.
        ticks: control ticks T logged.
        links: link entities logged.
        sim_time_s: simulated time, s.
        simulate_s: wall time of ``cpgwalk.walk``.
        log_s: wall time of ``log_rollout``.
        close_s: wall time of flushing and closing the file sink.
        file_bytes: size of the recording.
        repeat: runs timed.
    """

    preset: str
    steps_requested: int
    steps: int
    end_reason: str
    ticks: int
    links: int
    sim_time_s: float
    simulate_s: float
    log_s: float
    close_s: float
    file_bytes: int
    repeat: int

    @property
    def ratio(self) -> float:
        """(log + close) / simulate."""
        return (self.log_s + self.close_s) / self.simulate_s if self.simulate_s > 0 else float("inf")

    def to_dict(self) -> dict[str, Any]:
        """The fields, :attr:`ratio` and the target ratio, for JSON."""
        return {**asdict(self), "ratio": self.ratio, "target_ratio": TARGET_RATIO}


def measure(
    *, preset: str | None = None, steps: int = 15, seed: int = 0, repeat: int = 5, max_time: float | None = None
) -> VizBench:
    """Simulate and log the same episode ``repeat`` times (plus a warm-up) and return the median timings.

    Raises:
        InvalidParameterError: ``repeat`` < 1.
    """
    import rerun as rr

    import cpgwalk
    from cpgwalk import viz

    if repeat < 1:
        raise InvalidParameterError(f"invalid parameter `repeat` = {repeat}: must be >= 1")

    name = preset or "walk"
    params = _params(name, "preset")
    walk_kwargs: dict[str, Any] = {"steps": steps, "seed": seed}
    if max_time is not None:
        walk_kwargs["max_time"] = max_time
    sims, logs, closes = [], [], []
    with tempfile.TemporaryDirectory(prefix="cpgwalk_bench_viz_") as tmp:
        path = Path(tmp) / "bench.rrd"
        for k in range(repeat + 1):
            t0 = time.perf_counter()
            rollout = cpgwalk.walk(params, **walk_kwargs)
            t1 = time.perf_counter()
            rec = rr.RecordingStream("cpgwalk_bench_viz")
            rec.set_log_time_enabled(False)
            rec.save(path)
            t2 = time.perf_counter()
            viz.log_rollout(rollout, rec)
            t3 = time.perf_counter()
            rec.flush()
            rec.disconnect()
            t4 = time.perf_counter()
            if k > 0:  # the first run warms up imports and caches
                sims.append(t1 - t0)
                logs.append(t3 - t2)
                closes.append(t4 - t3)
        size = path.stat().st_size
        links = len(set(viz.load_model_shapes(rollout.model_path).visuals) & set(rollout.link_names))
    return VizBench(
        preset=name,
        steps_requested=steps,
        steps=len(rollout.step_times),
        end_reason=rollout.end_reason,
        ticks=rollout.n_ticks,
        links=links,
        sim_time_s=float(rollout.time[-1]) if rollout.n_ticks else 0.0,
        simulate_s=statistics.median(sims),
        log_s=statistics.median(logs),
        close_s=statistics.median(closes),
        file_bytes=size,
        repeat=repeat,
    )


def report(b: VizBench) -> str:
    """The benchmark as a few lines of text."""
    verdict = "meets" if b.ratio < TARGET_RATIO else "misses"
    return "\n".join(
        [
            f"episode: preset {b.preset}, {b.steps} of {b.steps_requested} steps ({b.end_reason}), {b.ticks} ticks, "
            f"{b.sim_time_s:.2f} s simulated, {b.links} links",
            f"simulate: {b.simulate_s * 1e3:.1f} ms   log_rollout: {b.log_s * 1e3:.1f} ms   "
            f"close file: {b.close_s * 1e3:.1f} ms   ({b.file_bytes / 1e6:.2f} MB, medians of {b.repeat})",
            f"logging / simulation: {100 * b.ratio:.1f} % ({verdict} the < {100 * TARGET_RATIO:.0f} % target)",
        ]
    )
