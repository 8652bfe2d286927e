"""Where a recording goes, chosen on the command line the way Rerun users expect.

``--save FILE.rrd`` (headless; open later with ``rerun FILE.rrd``), ``--spawn`` (a native viewer),
``--connect [URL]`` (a running viewer), ``--serve`` (a gRPC server plus the web viewer, until Ctrl-C).
Rerun's own ``rr.script_add_args`` spawns a viewer by default and takes the URL as a separate ``--url``; a
headless default (a file) suits simulations run on servers and in CI, hence this small group of our own.
Shared by ``cpgwalk walk``, ``optimize`` and ``experiment``.
"""

from __future__ import annotations

import argparse
import socket
import sys
import time
from pathlib import Path
from typing import Any, TextIO

from ..exceptions import MissingFileError, ViewerConnectionError
from ._rerun import import_rerun

#: Where ``--connect`` without a URL streams to: a viewer on this machine (Rerun's default port).
DEFAULT_CONNECT_URL = "rerun+http://127.0.0.1:9876/proxy"
#: Ports ``--serve`` opens by default (Rerun's defaults): the gRPC server that holds the recording, and the web
#: viewer's page.
GRPC_PORT = 9876
WEB_VIEWER_PORT = 9090
#: Where ``--serve``'s gRPC server listens by default: this machine only, so nobody else on the network can read
#: the recording. ``--bind 0.0.0.0`` serves every interface.
DEFAULT_BIND = "127.0.0.1"
#: Longest wait for a viewer to take the data when closing a streaming sink, s.
FLUSH_TIMEOUT_S = 30.0


def add_sink_args(parser: argparse.ArgumentParser, *, default_save: str | None = "recording.rrd") -> None:
    """Add the mutually exclusive ``--save/--spawn/--connect/--serve`` flags.

    Args:
        parser: the (sub)command's parser.
        default_save: the file to save to when no sink flag is given; None records nothing then.
    """
    default = f"default: --save {default_save}" if default_save else "default: no recording"
    group = parser.add_argument_group("recording (Rerun)", f"where the Rerun recording goes ({default})")
    sinks = group.add_mutually_exclusive_group()
    sinks.add_argument("--save", metavar="FILE.rrd", help="write the recording to a file (open it: rerun FILE.rrd)")
    sinks.add_argument("--spawn", action="store_true", help="stream to a newly started Rerun viewer")
    sinks.add_argument(
        "--connect",
        metavar="URL",
        nargs="?",
        const=DEFAULT_CONNECT_URL,
        help=f"stream to a running Rerun viewer (default URL: {DEFAULT_CONNECT_URL})",
    )
    sinks.add_argument("--serve", action="store_true", help="serve over gRPC and open the web viewer (Ctrl-C ends)")
    group.add_argument(
        "--bind",
        metavar="ADDR",
        default=DEFAULT_BIND,
        help=f"with --serve: the address the gRPC server (the recording) listens on (default: {DEFAULT_BIND}, this "
        "machine only; 0.0.0.0 for every interface). The web viewer's page is served on every interface whatever "
        "this says (Rerun's serve_web_viewer takes no address); it holds no data",
    )
    group.add_argument(
        "--grpc-port",
        type=_port,
        metavar="PORT",
        default=GRPC_PORT,
        help=f"with --serve: the gRPC server's port (default: {GRPC_PORT})",
    )
    group.add_argument(
        "--web-port",
        type=_port,
        metavar="PORT",
        default=WEB_VIEWER_PORT,
        help=f"with --serve: the web viewer's port (default: {WEB_VIEWER_PORT})",
    )
    parser.set_defaults(sink_default_save=default_save)


def sink_description(args: argparse.Namespace) -> str | None:
    """A one-line account of where the recording goes, or None if nowhere."""
    if args.spawn:
        return "streaming to a new Rerun viewer"
    if args.connect:
        return f"streaming to the Rerun viewer at {args.connect}"
    if args.serve:
        return "serving the recording over gRPC with the web viewer"
    path = _save_path(args)
    if path is None:
        return None
    given = "" if args.save else " (no sink given: default)"
    return f"saving the recording to {path}{given}; open it with: rerun {path}"


def open_sink(args: argparse.Namespace, app_id: str, *, blueprint: Any = None, recording_id: str | None = None) -> Any:
    """Open the recording the parsed sink flags ask for.

    The stream does not stamp wall-clock ``log_time`` on rows, so a saved file holds only the simulation's
    timelines.

    Args:
        args: parsed arguments of a parser set up with :func:`add_sink_args`.
        app_id: the Rerun application id (e.g. ``"cpgwalk_walk"``).
        blueprint: the default layout sent with the recording.
        recording_id: a fixed recording id; None draws a random one.

    Returns:
        The ``rerun.RecordingStream``, or None when no sink was asked for and there is no default.

    Raises:
        MissingFileError: the file to save to is in a directory that does not exist.
        ImportError: rerun-sdk is not installed.
    """
    check_sink_args(args)
    path = None if (args.spawn or args.connect or args.serve) else _save_path(args)
    if path is None and not (args.spawn or args.connect or args.serve):
        return None
    rr = import_rerun()
    rec = rr.RecordingStream(app_id, recording_id=recording_id)
    rec.set_log_time_enabled(False)
    if args.spawn:
        rec.spawn(default_blueprint=blueprint)
    elif args.connect:
        rec.connect_grpc(args.connect, default_blueprint=blueprint)
    elif args.serve:
        # Rerun logs a taken gRPC port and carries on serving nothing, so the port is tried first.
        _check_port(args.bind, args.grpc_port, "--grpc-port")
        server = rr.GrpcServerSink(bind_ip=args.bind, port=args.grpc_port)
        rec.set_sinks(server, default_blueprint=blueprint)
        try:
            rr.serve_web_viewer(web_port=args.web_port, open_browser=True, connect_to=server.uri)
        except RuntimeError as exc:  # rerun's error for a taken port
            rec.disconnect()
            raise ViewerConnectionError(
                f"cannot serve the web viewer on port {args.web_port} ({exc}); pick another with --web-port"
            ) from None
        args.serve_url = server.uri
    else:
        rec.save(path, default_blueprint=blueprint)
    return rec


def check_sink_args(args: argparse.Namespace) -> None:
    """Fail early (before a long simulation) on a sink that cannot work: a file in a missing directory.

    Raises:
        MissingFileError: the directory of the file to save to does not exist.
    """
    if args.spawn or args.connect or args.serve:
        return
    path = _save_path(args)
    if path is not None and not path.parent.is_dir():
        raise MissingFileError(f"cannot save the recording to {path}: directory {path.parent} does not exist")


def close_sink(rec: Any, args: argparse.Namespace, *, out: TextIO = sys.stderr) -> None:
    """Finish the recording: flush it, keep serving until Ctrl-C with ``--serve``, then close the sink.

    A saved file is complete (footer and chunk manifest written) when this returns.

    Raises:
        ViewerConnectionError: a viewer (``--spawn``/``--connect``) could not be reached.
    """
    if rec is None:
        return
    try:
        rec.flush(timeout_sec=FLUSH_TIMEOUT_S)
    except RuntimeError as exc:  # rerun raises RuntimeError when a viewer cannot be reached
        rec.disconnect()
        raise ViewerConnectionError(f"the recording did not reach the viewer: {exc}") from None
    if args.serve:
        url = getattr(args, "serve_url", "?")
        print(f"serving {url} with the web viewer at http://localhost:{args.web_port}; Ctrl-C stops", file=out)
        try:
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            pass
    rec.disconnect()


def _port(text: str) -> int:
    """A TCP port number, 1-65535, as argparse's ``type``."""
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port is 1-65535, not {port}")
    return port


def _check_port(host: str, port: int, flag: str) -> None:
    """Raise ViewerConnectionError naming ``port`` and ``flag`` if ``host:port`` cannot be listened on."""
    try:
        with socket.create_server((host, port)):
            pass
    except OSError as exc:
        raise ViewerConnectionError(
            f"cannot serve the recording on {host}:{port} ({exc.strerror or exc}); pick another port with {flag}"
        ) from None


def _save_path(args: argparse.Namespace) -> Path | None:
    name = args.save or getattr(args, "sink_default_save", None)
    return Path(name) if name else None
