"""The parallel benchmark's arithmetic (the timing itself is a benchmark, not a test): the schedule bound it
compares the measured generation times with, and its report."""

from __future__ import annotations

import pytest

from cpgwalk.bench.parallel import format_report, makespan


def test_the_schedule_bound_is_the_work_or_the_slowest_episode():
    assert makespan([1.0] * 4, 1) == pytest.approx(4.0)
    assert makespan([1.0] * 4, 2) == pytest.approx(2.0)
    # One slow episode bounds the generation however many actors there are.
    assert makespan([3.0, 1.0, 1.0, 1.0], 2) == pytest.approx(3.0)
    assert makespan([3.0, 1.0, 1.0, 1.0], 8) == pytest.approx(3.0)
    # 20 episodes on 20 actors: one each; on 8 actors the sub-batches are single episodes, dealt as actors free.
    assert makespan([1.0] * 20, 20) == pytest.approx(1.0)
    assert makespan([1.0] * 20, 8) == pytest.approx(3.0)


def test_the_report_states_targets_and_the_saturation_point():
    stats = {"median": 1.0, "min": 0.9, "max": 1.1}
    row = {"generation_s": stats, "work_bound_s": 1.0, "slowest_episode_s": 0.5, "makespan_s": 1.0}
    r = {
        "population": 20,
        "rounds": 3,
        "load_before": "0.1",
        "load_after": "0.2",
        "episode_s": {"median": 0.5, "min": 0.1, "max": 2.0, "total": 10.0},
        "real": {k: stats for k in ("threads_1", "threads_2", "ray_1", "ray_2")},
        "ray_speedup": 1.9,
        "threads_speedup": 1.95,
        "overhead_per_episode_s": {"1": 0.004, "2": 0.02},
        "overhead_share": {"1": 0.008, "2": 0.08},
        "identical": True,
        "scale_out": {
            "cost_scale": 0.25,
            "saturates_at": 16,
            "rows": [row | {"actors": n, "speedup": 1.0, "overhead_s": 0.0, "sub_batches": 20} for n in (1, 2)],
        },
    }
    text = format_report(r)
    assert "1.90x (target >= 1.8x: met)" in text
    assert "0.8% of an episode (target under 5%: met)" in text
    assert "8.0% of an episode (target under 5%: not met)" in text
    assert "beyond N = 16" in text
