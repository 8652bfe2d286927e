"""Recording sinks, blueprints, the optimizer's fitness curves, and ``import cpgwalk`` without rerun."""

from __future__ import annotations

import argparse
import socket
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import cpgwalk
from cpgwalk import viz

rr = pytest.importorskip("rerun")
from rerun.chunk import RrdReader  # noqa: E402


def _parse(argv: list[str], default_save: str | None = "rec.rrd") -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    viz.add_sink_args(parser, default_save=default_save)
    return parser.parse_args(argv)


def _rows(path: Path) -> Counter[str]:
    rows: Counter[str] = Counter()
    for chunk in RrdReader(path).store().stream().filter(is_static=False).to_chunks():
        rows[chunk.entity_path] += chunk.num_rows
    return rows


def test_sink_flags_are_mutually_exclusive_with_a_headless_default(capsys: pytest.CaptureFixture[str]) -> None:
    args = _parse([])
    assert not (args.spawn or args.serve or args.connect) and args.save is None
    assert "rec.rrd" in (viz.sink_description(args) or "") and "default" in (viz.sink_description(args) or "")
    assert _parse(["--connect"]).connect == "rerun+http://127.0.0.1:9876/proxy"
    assert _parse(["--connect", "rerun+http://10.0.0.2:9876/proxy"]).connect == "rerun+http://10.0.0.2:9876/proxy"
    assert viz.sink_description(_parse([], default_save=None)) is None
    with pytest.raises(SystemExit):
        _parse(["--save", "a.rrd", "--spawn"])
    assert "not allowed with argument" in capsys.readouterr().err


def test_open_sink_saves_a_complete_file_with_the_blueprint(tmp_path: Path) -> None:
    path = tmp_path / "opt.rrd"
    args = _parse(["--save", str(path)])
    rec = viz.open_sink(args, "cpgwalk_test", blueprint=viz.make_optimization_blueprint())
    history = {
        "generation": np.arange(4),
        "best": np.array([3.0, 2.0, 1.5, 1.2]),
        "mean": np.array([5.0, 4.0, 3.0, 2.5]),
        "worst": np.array([9.0, 8.0, 7.0, 6.0]),
        "nfev": np.array([20, 40, 60, 80]),
        "wall_time_s": np.array([0.5, 1.0, 1.5, 2.0]),
    }
    viz.log_optimization(history, rec)
    viz.close_sink(rec, args)
    reader = RrdReader(path)
    assert [b.application_id for b in reader.blueprints()] == ["cpgwalk_test"]
    rows = _rows(path)
    for name in ("fitness/best", "fitness/mean", "fitness/worst", "nfev", "wall_time_s"):
        assert rows[f"/optimization/{name}"] == 4
    (chunk,) = RrdReader(path).stream().filter(content="/optimization/fitness/best", is_static=False).to_chunks()
    batch = chunk.to_record_batch()
    assert batch.column("Scalars:scalars").to_pylist() == [[3.0], [2.0], [1.5], [1.2]]
    assert batch.column("generation").to_pylist() == [0, 1, 2, 3]


def test_open_sink_refuses_a_missing_directory(tmp_path: Path) -> None:
    with pytest.raises(cpgwalk.MissingFileError, match="does not exist"):
        viz.open_sink(_parse(["--save", str(tmp_path / "no" / "such.rrd")]), "cpgwalk_test")
    assert viz.open_sink(_parse([], default_save=None), "cpgwalk_test") is None


def test_a_qea_history_record_logs_every_column(tmp_path: Path) -> None:
    history = cpgwalk.qea_minimize(lambda x: float(x @ x), [(-1.0, 1.0)], generations=3, population=2).history
    rec = rr.RecordingStream("cpgwalk_test")
    path = tmp_path / "q.rrd"
    rec.save(path)
    viz.log_optimization(history, rec)
    rec.disconnect()
    expected = {"/optimization/fitness/best", "/optimization/fitness/mean", "/optimization/fitness/worst"}
    expected |= {"/optimization/nfev", "/optimization/wall_time_s"}
    assert dict(_rows(path)) == dict.fromkeys(expected, len(history))


def test_optimization_history_may_be_an_object_with_missing_fields(tmp_path: Path) -> None:
    class History:
        generation = np.arange(3)
        best = np.array([1.0, 0.5, 0.25])

    rec = rr.RecordingStream("cpgwalk_test")
    path = tmp_path / "h.rrd"
    rec.save(path)
    viz.log_optimization(History(), rec)
    rec.disconnect()
    assert dict(_rows(path)) == {"/optimization/fitness/best": 3}


@pytest.mark.parametrize(
    ("history", "match"),
    [
        ({"best": [1.0]}, "no 'generation'"),
        ({"generation": [0, 1], "best": [1.0]}, "'best' has shape"),
    ],
)
def test_bad_histories_are_refused(history: dict[str, list[float]], match: str) -> None:
    rec = rr.RecordingStream("cpgwalk_test")
    rec.memory_recording()
    with pytest.raises(cpgwalk.InvalidParameterError, match=match):
        viz.log_optimization(history, rec)


def test_blueprint_views_the_logged_entities() -> None:
    bp = viz.make_blueprint()
    assert isinstance(bp, rr.blueprint.Blueprint)
    views = []

    def walk(node: object) -> None:
        for child in getattr(node, "contents", []) or []:
            walk(child)
        if hasattr(node, "origin"):
            views.append(str(node.origin))

    walk(bp.root_container)
    expected = {"/world", "/plots/foot_forces", "/plots/cpg", "/plots/perr", "/plots/hip/PCOHY", "/events"}
    expected |= {f"/plots/ankles/{c}" for c in ("PLX", "PRX", "PLZ", "PRZ")}
    expected |= {f"/plots/sole_forces/{foot}" for foot in ("left", "right")}
    assert expected <= set(views)


def test_cpgwalk_imports_without_rerun() -> None:
    code = (
        "import sys; sys.modules['rerun'] = None\n"
        "import cpgwalk, cpgwalk.viz, cpgwalk.cli\n"
        "try:\n"
        "    cpgwalk.viz.make_blueprint()\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "pip install 'cpgwalk[viz]'" in out.stdout


def _free_port() -> int:
    with socket.create_server(("127.0.0.1", 0)) as s:
        return s.getsockname()[1]


def _listening_hosts(port: int) -> set[str]:
    """The local addresses of this machine's TCP sockets listening on ``port`` (Linux: /proc/net/tcp, state 0A)."""
    hosts = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        addr, hex_port = local.split(":")
        if state == "0A" and int(hex_port, 16) == port:
            hosts.add(socket.inet_ntoa(bytes.fromhex(addr)[::-1]))
    return hosts


def test_serve_listens_on_loopback_unless_bind_says_otherwise(monkeypatch: pytest.MonkeyPatch) -> None:
    # The real web viewer is started; BROWSER=true makes the "open a browser" step a no-op.
    monkeypatch.setenv("BROWSER", "true")
    for argv, expected in (([], "127.0.0.1"), (["--bind", "0.0.0.0"], "0.0.0.0")):
        grpc_port, web_port = _free_port(), _free_port()
        args = _parse(["--serve", "--grpc-port", str(grpc_port), "--web-port", str(web_port), *argv])
        rec = viz.open_sink(args, "cpgwalk_test")
        try:
            assert f":{grpc_port}/" in args.serve_url
            assert _listening_hosts(grpc_port) == {expected}
        finally:
            rec.disconnect()


@pytest.mark.parametrize("which", ["--grpc-port", "--web-port"])
def test_serve_on_a_taken_port_names_the_port_and_the_flag(which: str, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("BROWSER", "true")
    ports = {"--grpc-port": _free_port(), "--web-port": _free_port()}
    with socket.create_server(("0.0.0.0", ports[which])):
        args = _parse(["--serve", *(x for k, p in ports.items() for x in (k, str(p)))])
        with pytest.raises(cpgwalk.ViewerConnectionError, match=rf"{ports[which]}.*{which}"):
            viz.open_sink(args, "cpgwalk_test")


def test_walk_serve_on_a_taken_port_is_one_line_exit_2(monkeypatch: pytest.MonkeyPatch) -> None:
    port = _free_port()
    with socket.create_server(("0.0.0.0", port)):
        cmd = [sys.executable, "-m", "cpgwalk", "walk", "--steps", "1", "--max-time", "0.5", "--serve"]
        out = subprocess.run([*cmd, "--web-port", str(port)], capture_output=True, text=True, timeout=300)
    assert out.returncode == 2
    errors = [line for line in out.stderr.splitlines() if line.startswith("cpgwalk walk: error: ")]
    assert len(errors) == 1 and "Traceback" not in out.stderr, out.stderr
    assert str(port) in errors[0] and "--web-port" in errors[0]


@pytest.mark.parametrize("bad", ["0", "70000", "http"])
def test_serve_ports_out_of_range_are_argument_errors(bad: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        _parse(["--serve", "--web-port", bad])
    assert exit_.value.code == 2 and "--web-port" in capsys.readouterr().err
