"""The live explorer as a web page elsewhere would meet it: a real `hexa-pin explore` process
asked with foreign Host and Origin headers, other content types, bad fields, deep and large
bodies, export folders outside its own; and stopped by Ctrl-C and SIGTERM (exit 130, 143)."""

from __future__ import annotations

import http.client
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
from helpers import write_front
from safety_util import held_lock

from hexa_pin.families.hexa.paper import PAPER_DESIGN_60
from hexa_pin.io.locks import file_lock_path
from hexa_pin.viz.explorer_requests import MAX_BODY_BYTES, NAME_MAX_BYTES

#: Seconds for the server to print its URL: imports (meshcat, plotly) and, on a fresh
#: checkout, compiling the kernel.
START_TIMEOUT_S = 600.0
#: Seconds for the server to exit after a signal.
STOP_TIMEOUT_S = 60.0
#: Seconds one request may take (an export scores the design first).
REQUEST_TIMEOUT_S = 120.0
GAMMA = [float(v) for v in PAPER_DESIGN_60]
POSE = [0.0, 0.0, 0.3, 0.0, 0.0, 0.0]


@dataclass
class Explorer:
    proc: subprocess.Popen[str]
    port: int
    token: str
    cwd: Path

    @property
    def host(self) -> str:
        return f"127.0.0.1:{self.port}"

    def ask(self, method: str, path: str, body: bytes | None = None,
            headers: dict[str, str] | None = None) -> tuple[int, dict]:
        """(status, JSON answer or {}) of one request with exactly these headers."""
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=REQUEST_TIMEOUT_S)
        try:
            conn.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
            for key, value in (headers or {}).items():
                conn.putheader(key, value)
            conn.putheader("Content-Length", str(len(body or b"")))
            conn.endheaders(body)
            reply = conn.getresponse()
            text = reply.read()
        finally:
            conn.close()
        try:
            return reply.status, json.loads(text)
        except ValueError:
            return reply.status, {"text": text.decode("utf-8", "replace")}

    def post(self, path: str, data: object, **overrides: str) -> tuple[int, dict]:
        """A POST as the page sends it (own Host and Origin, JSON, the token), but for
        `overrides` (header name with '_' for '-'; a value "" leaves the header out)."""
        headers = {"Host": self.host, "Origin": f"http://{self.host}",
                   "Content-Type": "application/json", "X-Hexa-Token": self.token}
        for key, value in overrides.items():
            headers[key.replace("_", "-")] = value
        headers = {k: v for k, v in headers.items() if v}
        body = data if isinstance(data, bytes) else json.dumps(data).encode()
        return self.ask("POST", path, body, headers)

    def stop(self, sig: int = signal.SIGINT) -> tuple[int, str, str]:
        """Signal the server; (exit status, stdout, stderr)."""
        self.proc.send_signal(sig)
        out, err = self.proc.communicate(timeout=STOP_TIMEOUT_S)
        return self.proc.returncode, out, err


def start(run_dir: Path, cwd: Path, *extra: str) -> Explorer:
    """`hexa-pin explore RUN` as a real process started in `cwd`, once it prints its URL."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen([sys.executable, "-m", "hexa_pin.cli", "explore", str(run_dir),
                             *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=env, cwd=cwd)
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert time.monotonic() < deadline and line.startswith("explore: http://"), line
        port = int(line.split()[1].rstrip("/").rsplit(":", 1)[1])
        explorer = Explorer(proc, port, "", cwd)
        status, page = explorer.ask("GET", "/", headers={"Host": explorer.host})
        assert status == 200
        html = page["text"]
        begin = html.index('<script type="application/json" id="explorer-data">') + 51
        data = json.loads(html[begin: html.index("</script>", begin)].replace("<\\/", "</"))
        explorer.token = data["token"]
    except BaseException:  # a server that never became usable is not left running
        proc.kill()
        proc.communicate()
        raise
    return explorer


@pytest.fixture(scope="module")
def explorer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Explorer]:
    base = tmp_path_factory.mktemp("server")
    run_dir = write_front(base / "run", [PAPER_DESIGN_60])
    cwd = base / "started_here"
    cwd.mkdir()
    server = start(run_dir, cwd)
    try:
        yield server
    finally:
        if server.proc.poll() is None:
            server.proc.kill()
        server.proc.communicate()


@pytest.mark.slow
def test_a_foreign_host_gets_neither_the_page_nor_its_token(explorer: Explorer) -> None:
    port = explorer.port
    for host in (f"attacker.example:{port}", "127.0.0.1", f"127.0.0.1:{port + 1}"):
        status, reply = explorer.ask("GET", "/", headers={"Host": host})
        assert status == 403 and explorer.token not in json.dumps(reply), (host, reply)
        assert "Host" in reply["message"]
    status, _ = explorer.ask("GET", "/", headers={"Host": f"localhost:{explorer.port}"})
    assert status == 200
    status, reply = explorer.ask("GET", "/api/design?rank=1", headers={
        "Host": f"attacker.example:{explorer.port}", "X-Hexa-Token": explorer.token})
    assert status == 403


@pytest.mark.slow
def test_a_state_changing_request_needs_its_own_origin_and_json(explorer: Explorer) -> None:
    export = {"folder": "pkg_origin", "gamma": GAMMA, "rank": None, "force": False}
    refused = [
        {"Origin": "http://attacker.example"},
        {"Origin": ""},  # none
        {"Host": f"attacker.example:{explorer.port}",
         "Origin": f"http://attacker.example:{explorer.port}"},  # DNS rebinding
        {"Content_Type": "text/plain"},
        {"Content_Type": "application/x-www-form-urlencoded"},
        {"X_Hexa_Token": "wrong"},
    ]
    for headers in refused:
        status, reply = explorer.post("/api/export", export, **headers)
        assert status == 403, (headers, status, reply)
    assert not (explorer.cwd / "pkg_origin").exists()
    status, reply = explorer.post("/api/score", {"gamma": GAMMA, "pose": POSE},
                                  Content_Type="application/json; charset=utf-8")
    assert status == 200 and reply["eta_J"] > 0.0


@pytest.mark.slow
def test_the_export_writes_under_its_folder_only(explorer: Explorer, tmp_path: Path) -> None:
    outside = tmp_path / "outside"
    for folder in ("../escaped", str(outside), "sub/../../escaped",
                   str(explorer.cwd.parent / "abs_pkg")):
        status, reply = explorer.post("/api/export", {"folder": folder, "gamma": GAMMA})
        assert status == 400 and reply["field"] == "folder", (folder, reply)
        assert "outside the export folder" in reply["message"]
    outside.mkdir()
    (explorer.cwd / "link").symlink_to(outside)  # a way out through a symbolic link
    status, reply = explorer.post("/api/export", {"folder": "link/pkg", "gamma": GAMMA})
    assert status == 400 and reply["field"] == "folder", reply
    assert list(outside.iterdir()) == [] and not (explorer.cwd.parent / "escaped").exists()
    status, reply = explorer.post("/api/export", {"folder": "pkg", "gamma": GAMMA, "rank": 1})
    assert status == 200 and reply["ok"], reply
    assert (explorer.cwd / "pkg" / "urdf" / "hexa.urdf").is_file()
    inside = str(explorer.cwd / "pkg2")  # an absolute path inside it is fine
    status, reply = explorer.post("/api/export", {"folder": inside, "gamma": GAMMA})
    assert status == 200 and reply["ok"], reply


@pytest.mark.slow
def test_bad_fields_are_a_400_naming_them(explorer: Explorer) -> None:
    status, reply = explorer.post("/api/export", {"folder": "kept", "gamma": GAMMA})
    assert status == 200 and reply["ok"], reply
    urdf = explorer.cwd / "kept" / "urdf" / "hexa.urdf"
    before = urdf.stat().st_mtime_ns
    deep = b"[" * (MAX_BODY_BYTES // 2) + b"]" * (MAX_BODY_BYTES // 2)
    cases = [
        ("/api/export", {"folder": "kept", "gamma": GAMMA, "force": "false"}, "force"),
        ("/api/export", {"folder": "kept", "gamma": GAMMA, "force": 1}, "force"),
        ("/api/export", {"folder": ["a"], "gamma": GAMMA}, "folder"),
        ("/api/export", {"folder": "a\x00b", "gamma": GAMMA}, "folder"),
        ("/api/export", {"folder": "n" * 300, "gamma": GAMMA}, "folder"),
        ("/api/export", {"folder": "x", "gamma": GAMMA, "rank": True}, "rank"),
        ("/api/export", {"folder": "x", "gamma": "0.2,0.1"}, "gamma"),
        ("/api/score", {"gamma": GAMMA, "pose": [0, 0, "0.3", 0, 0, 0]}, "pose"),
        ("/api/score", b'{"gamma": [1e999, 0, 0, 0, 0], "pose": [0, 0, 0.3, 0, 0, 0]}',
         "gamma"),
        ("/api/maps", {"gamma": {"r_B": 1}}, "gamma"),
        ("/api/score", deep, "body"),
        ("/api/score", b'{"gamma": NaN}', "body"),
        ("/api/score", b"[1, 2]", "body"),
        ("/api/score", b'{"gamma": ' + b"9" * 5000 + b"}", "body"),
        ("/api/score", b"\xff\xfe", "body"),
    ]
    for path, data, field in cases:
        status, reply = explorer.post(path, data)
        assert status == 400 and reply["field"] == field, (path, field, status, reply)
        assert field in reply["message"], reply
    assert urdf.stat().st_mtime_ns == before  # "force": "false" replaced nothing
    assert not (explorer.cwd / "['a']").exists() and not (explorer.cwd / "x").exists()
    try:  # over the cap: tornado answers 400 before reading it, and closes the connection
        status, _ = explorer.post("/api/score", b" " * (MAX_BODY_BYTES + 1))
    except ConnectionError:
        status = 400
    assert status == 400
    assert len("n" * 300) > NAME_MAX_BYTES


@pytest.mark.slow
def test_an_export_into_a_folder_another_process_writes_is_refused(explorer: Explorer) -> None:
    folder = explorer.cwd / "busy"
    with held_lock(file_lock_path(folder), pid=4242):
        status, reply = explorer.post("/api/export", {"folder": "busy", "gamma": GAMMA})
    assert status == 200 and not reply["ok"] and "process 4242" in reply["message"], reply
    assert not folder.exists()


@pytest.mark.slow
def test_zz_the_log_holds_no_traceback_and_no_500(explorer: Explorer) -> None:
    """Last in the module: stops the shared server to read its log."""
    code, out, err = explorer.stop(signal.SIGINT)
    assert "Traceback" not in err and " 500 " not in err, err
    assert code == 130, err
    assert err.strip().splitlines()[-1] == "hexa-pin explore: interrupted", err
    assert "explore: stopped" in out


@pytest.mark.slow
def test_sigterm_ends_the_server_with_143_and_export_dir_is_the_root(tmp_path: Path) -> None:
    run_dir = write_front(tmp_path / "run", [PAPER_DESIGN_60])
    exports = tmp_path / "exports"
    exports.mkdir()
    server = start(run_dir, tmp_path, "--export-dir", str(exports))
    try:
        status, reply = server.post("/api/export", {"folder": "pkg", "gamma": GAMMA})
        assert status == 200 and reply["ok"] and (exports / "pkg" / "package.xml").is_file()
        status, reply = server.post("/api/export", {"folder": "../pkg", "gamma": GAMMA})
        assert status == 400 and not (tmp_path / "pkg").exists(), reply
        code, _, err = server.stop(signal.SIGTERM)
    finally:
        if server.proc.poll() is None:
            server.proc.kill()
    assert code == 143, err
    assert err.strip().splitlines()[-1] == "hexa-pin explore: terminated", err
    with pytest.raises(OSError):
        http.client.HTTPConnection("127.0.0.1", server.port, timeout=5).connect()


def test_export_dir_must_be_a_folder(tmp_path: Path, capsys) -> None:
    from hexa_pin.cli import main

    run_dir = write_front(tmp_path / "run", [PAPER_DESIGN_60])
    assert main(["explore", str(run_dir), "--export-dir", str(tmp_path / "missing")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--export-dir" in err, err


def test_body_depth_counts_brackets_outside_strings_only() -> None:
    from hexa_pin.viz.explorer_requests import MAX_JSON_DEPTH, BadField, parse_body

    deep_in_a_string = {"folder": "[[[[[[[[{{{{{{", "note": 'a "quoted" [[[[[[[[ text'}
    assert parse_body(json.dumps(deep_in_a_string).encode()) == deep_in_a_string
    nested: object = 1
    for _ in range(MAX_JSON_DEPTH - 1):
        nested = [nested]
    assert parse_body(json.dumps({"a": nested}).encode()) == {"a": nested}  # at the cap
    with pytest.raises(BadField, match=f"nests {MAX_JSON_DEPTH + 1} deep"):
        parse_body(json.dumps({"a": [nested]}).encode())
    assert parse_body(b"") == {}
