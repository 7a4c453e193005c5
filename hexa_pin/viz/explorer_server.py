"""The live explorer: the page and its answers served by tornado on one local port.

Tornado (meshcat's own web framework, so no new dependency) serves the page, plotly.js and
meshcat's viewer, and four JSON routes: `api/design?rank=K` (a front design, as
`explorer.design_panel`), `api/score` (a slider move, `explorer.live_score`), `api/maps`
(its plane maps once the sliders rest, `explorer.live_maps`) and `api/export`
(a description package, `hexa_pin.families.hexa.model.package`, under the export folder only). The
routes answer only requests that carry the page's token, every request must be for the
server's own address and a state-changing one come from its own page
(`hexa_pin.viz.explorer_requests`), so another site open in the same browser cannot drive
them; a refused request is a 4xx with a JSON message naming what is wrong, never a 500.

`serve` binds 127.0.0.1 by default, on a free port unless one is asked for, prints the URL and
runs until Ctrl-C (or SIGTERM / SIGHUP), which it raises on (exit 130 / 143 at the command
line) once it has stopped; it starts no process of its own.
"""

from __future__ import annotations

import contextlib
import errno
import json
import secrets
import signal
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import tornado.httpserver
import tornado.ioloop
import tornado.netutil
import tornado.web

from hexa_pin.errors import HexaPinError, InvalidInputError
from hexa_pin.viz.explorer import ExplorerRun, design_panel, front_data, live_maps, live_score
from hexa_pin.viz.explorer_page import page_html, run_scene
from hexa_pin.viz.explorer_requests import (
    MAX_BODY_BYTES,
    BadField,
    ExportRequest,
    allowed_hosts,
    export_request,
    numbers,
    origin_refusal,
    parse_body,
)
from hexa_pin.viz.meshcat_scene import _stop_signals_interrupt, viewer_js

TOKEN_HEADER = "X-Hexa-Token"


class _Handler(tornado.web.RequestHandler):
    def initialize(self, app: _Explorer) -> None:
        self.explorer = app

    def prepare(self) -> None:
        headers = self.request.headers
        why = origin_refusal(self.request.method or "", headers.get("Host"),
                             headers.get("Origin"), headers.get("Content-Type"),
                             self.explorer.hosts)
        if why is None and self.request.path.startswith("/api/") and not \
                secrets.compare_digest(headers.get(TOKEN_HEADER, ""), self.explorer.token):
            why = f"no valid {TOKEN_HEADER} header: open the URL explore printed"
        if why is not None:
            self.refuse(403, why)

    def refuse(self, status: int, message: str, field: str | None = None) -> None:
        """Answer `status` with a JSON message (and the field it names, if any)."""
        self.set_status(status)
        self.reply({"ok": False, "error": message, "message": message, "field": field})

    def reply(self, body: dict[str, Any]) -> None:
        self.set_header("Content-Type", "application/json")
        self.set_header("Cache-Control", "no-store")
        self.finish(json.dumps(body, allow_nan=False))


class _JsonPost(_Handler):
    """A POST route: its body a JSON object, its fields checked by `answer`; a bad body or
    field is a 400 naming it."""

    def post(self) -> None:
        try:
            self.answer(parse_body(self.request.body or b""))
        except BadField as exc:
            self.refuse(400, str(exc), exc.field)

    def answer(self, data: dict[str, Any]) -> None:
        raise NotImplementedError


class _Page(_Handler):
    def get(self) -> None:
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.finish(self.explorer.page)


class _NoIcon(_Handler):
    def get(self) -> None:
        self.set_status(204)  # no icon: said so, instead of a logged 404
        self.finish()


class _Asset(_Handler):
    def get(self, name: str) -> None:
        text = self.explorer.assets.get(name)
        if text is None:
            raise tornado.web.HTTPError(404)
        self.set_header("Content-Type", "application/javascript; charset=utf-8")
        self.finish(text)


class _Design(_Handler):
    def get(self) -> None:
        try:
            rank = int(self.get_query_argument("rank"))
            self.reply(design_panel(self.explorer.run, rank))
        except (ValueError, HexaPinError) as exc:
            self.reply({"error": str(exc)})


class _Score(_JsonPost):
    def answer(self, data: dict[str, Any]) -> None:
        gamma, pose = numbers(data, "gamma", 5), numbers(data, "pose", 6)
        try:
            self.reply(live_score(self.explorer.run, gamma, pose))
        except HexaPinError as exc:
            self.reply({"design_error": str(exc), "gamma": [], "server_ms": 0.0})


class _Maps(_JsonPost):
    def answer(self, data: dict[str, Any]) -> None:
        gamma = numbers(data, "gamma", 5)
        try:
            self.reply(live_maps(self.explorer.run, gamma))
        except HexaPinError as exc:
            self.reply({"design_error": str(exc)})


class _Export(_JsonPost):
    def answer(self, data: dict[str, Any]) -> None:
        request = export_request(data, self.explorer.export_root)
        try:
            folder = self.explorer.export(request)
        except HexaPinError as exc:
            self.reply({"ok": False, "message": str(exc)})
            return
        self.reply({"ok": True, "message": f"wrote the description package {folder}"})


class _Explorer:
    """The state one server shares between its requests (read-only but for `export`)."""

    def __init__(self, run: ExplorerRun, hosts: frozenset[str], export_root: Path) -> None:
        self.run = run
        self.hosts = hosts
        self.export_root = export_root
        self.token = secrets.token_urlsafe(24)
        first = 1 if run.front is not None else None
        front = front_data(run)
        # design 1 seeds the page's maps (planes, axes); the page asks for every design
        seed = {"1": design_panel(run, 1)} if run.front is not None else {}
        self.page = page_html({"mode": "live", "front": front, "panels": seed,
                               "token": self.token, "first": first, "scene": run_scene(run)},
                              inline_assets=False)
        if run.front is not None:  # compile the kernel now, not on the first slider move
            live_score(run, run.front.gammas[0], front["pose_centre"])
        from plotly.offline import get_plotlyjs

        self.assets = {"plotly.js": get_plotlyjs(), "meshcat.js": viewer_js()}

    def export(self, request: ExportRequest) -> Path:
        """Write the package the page asks for: a front design by rank when its γ is the
        front's, else the slider's γ; under the package's lock, as `export-urdf --package`."""
        from hexa_pin.families.hexa.model.package import check_package_folder, write_package
        from hexa_pin.indices import global_indices
        from hexa_pin.io.package_files import package_lock

        folder, force, rank = request.folder, request.force, request.rank
        with package_lock(folder, "folder"):
            check_package_folder(folder, force, "folder")
            front = self.run.front
            if (rank is not None and front is not None and 1 <= rank <= len(front)
                    and np.array_equal(np.asarray(request.gamma), front.gammas[rank - 1])):
                design, source = self.run.ranked(rank), f"{self.run.run_dir}, rank {rank}"
            else:
                design = self.run.design(request.gamma)
                source = f"{self.run.run_dir}, a slider design"
            scores = global_indices(design, settings=self.run.settings)
            return write_package(design, folder, scores, self.run.settings, source, force,
                                 lock=False)

    def application(self) -> tornado.web.Application:
        args = {"app": self}
        return tornado.web.Application([
            (r"/", _Page, args),
            (r"/favicon.ico", _NoIcon, args),
            (r"/assets/([a-z]+\.js)", _Asset, args),
            (r"/api/design", _Design, args),
            (r"/api/score", _Score, args),
            (r"/api/maps", _Maps, args),
            (r"/api/export", _Export, args),
        ])


@contextlib.contextmanager
def _ctrl_c() -> Iterator[None]:
    """Ctrl-C stops the server even where SIGINT came ignored (a shell's background job)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def bind(host: str, port: int) -> list[Any]:
    """Listening sockets on host:port (0: a free port); InvalidInputError if it is taken."""
    try:
        return tornado.netutil.bind_sockets(port, address=host)
    except OSError as exc:
        if exc.errno == errno.EADDRINUSE:
            raise InvalidInputError(
                f"--port {port} on {host} is in use; give another or leave --port out to "
                "take a free one") from None
        raise InvalidInputError(f"--host {host} --port {port}: cannot listen ({exc.strerror})"
                                ) from None


def serve(run: ExplorerRun, host: str = "127.0.0.1", port: int = 0,
          ready: Callable[[str], None] = print, export_root: Path | None = None) -> None:
    """Serve the live explorer until Ctrl-C; `ready(url)` once it listens.

    Args:
        run: the run explored.
        host, port: where to listen (port 0: a free one).
        ready: called with the URL once the server listens.
        export_root: the folder the page's export writes under (default: the current one).

    Raises:
        InvalidInputError: the port is taken or the address cannot be listened on.
        KeyboardInterrupt: Ctrl-C, or `hexa_pin.errors.Terminated` on SIGTERM, once the
            server has stopped.
    """
    sockets = bind(host, port)  # a port in use is refused before the page is built
    bound = sockets[0].getsockname()
    root = Path.cwd() if export_root is None else Path(export_root)
    explorer = _Explorer(run, allowed_hosts(host, bound[1]), root)
    server = tornado.httpserver.HTTPServer(explorer.application(),
                                           max_body_size=MAX_BODY_BYTES)
    server.add_sockets(sockets)
    shown = f"[{bound[0]}]" if ":" in bound[0] else bound[0]
    loop = tornado.ioloop.IOLoop.current()
    try:
        with _stop_signals_interrupt(), _ctrl_c():
            ready(f"http://{shown}:{bound[1]}/")
            loop.start()
    finally:
        server.stop()
        loop.close(all_fds=True)
