"""The multi-server deployment (deploy/): its compose file and its nginx configuration.

There is no Docker daemon here, so the compose file is checked against the Compose
Specification's JSON schema (tests/data/compose-spec.json, from compose-spec/compose-spec)
and against the nginx files it mounts; the nginx configuration is checked by nginx itself
(``nginx -t``) and replayed: nginx, with the repository's own configuration, in front of two
real crosslink servers, with a dozen browsers' worth of sessions through it. Debian's nginx
is installed by scripts/test.sh; without it these tests fail, they do not skip.
"""

from __future__ import annotations

import asyncio
import collections
import concurrent.futures
import http.cookiejar
import json
import os
import re
import shutil
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import jsonschema
import pytest
import websockets
import yaml
from streamlit.proto.BackMsg_pb2 import BackMsg

from tests.browser.conftest import ARTIFACTS, ROOT, free_port, stop, wait_healthy
from tests.wsclient import run_script

DEPLOY = ROOT / "deploy"
COMPOSE = DEPLOY / "compose.yaml"
NGINX_CONF = DEPLOY / "nginx" / "crosslink.conf"
UPSTREAMS = DEPLOY / "nginx" / "upstreams.conf"
SCHEMA = Path(__file__).parent / "data" / "compose-spec.json"
INCLUDE = "/etc/nginx/crosslink-upstreams.conf"
LOG = "/var/log/nginx/crosslink.log"
NGINX = shutil.which("nginx") or "/usr/sbin/nginx"


def compose() -> dict:
    return yaml.safe_load(COMPOSE.read_text())


def validate(document: dict) -> None:
    """Against the Compose Specification (a draft-07 schema)."""
    jsonschema.Draft7Validator(json.loads(SCHEMA.read_text())).validate(document)


def test_the_compose_file_follows_the_compose_specification():
    validate(compose())


def test_a_broken_compose_file_is_caught_by_the_schema():
    """The check can fail: a misspelt key and a wrong type are refused."""
    bad = compose()
    bad["services"]["proxy"]["portz"] = ["8080:8080"]
    with pytest.raises(jsonschema.ValidationError):
        validate(bad)
    bad = compose()
    bad["services"]["proxy"]["ports"] = "8080:8080"
    with pytest.raises(jsonschema.ValidationError):
        validate(bad)


def test_compose_and_nginx_name_the_same_servers_and_files():
    services = compose()["services"]
    servers = {name for name in services if name != "proxy"}
    listed = set(re.findall(r"^server (\S+):8501;", UPSTREAMS.read_text(), flags=re.M))
    assert listed == {*servers} and len(servers) >= 2
    for name in servers:
        build = services[name]["build"]
        assert (DEPLOY / build["context"] / build["dockerfile"]).resolve() == ROOT / "Dockerfile"
    mounts = {v.split(":")[1]: v.split(":")[0] for v in services["proxy"]["volumes"]}
    assert (DEPLOY / mounts[INCLUDE]).resolve() == UPSTREAMS
    assert (DEPLOY / mounts["/etc/nginx/conf.d/default.conf"]).resolve() == NGINX_CONF
    assert f"include {INCLUDE};" in NGINX_CONF.read_text()
    [published] = services["proxy"]["ports"]
    listen = re.search(r"^\s*listen (\d+);", NGINX_CONF.read_text(), flags=re.M).group(1)
    assert published == f"{listen}:{listen}"


def _nginx_config(tmp: Path, port: int, backends: list[int]) -> Path:
    """The repository's configuration, with only the port, servers and log moved to ``tmp``."""
    text = NGINX_CONF.read_text()
    for old in (INCLUDE, LOG, "listen 8080;"):
        assert text.count(old) == 1, old  # the test replays this exact configuration
    upstreams = tmp / "upstreams.conf"
    upstreams.write_text("".join(f"server 127.0.0.1:{p};\n" for p in backends))
    site = tmp / "crosslink.conf"
    site.write_text(text.replace(INCLUDE, str(upstreams)).replace(LOG, str(tmp / "access.log"))
                    .replace("listen 8080;", f"listen 127.0.0.1:{port};"))  # fmt: skip
    main = tmp / "nginx.conf"
    main.write_text(
        f"pid {tmp / 'nginx.pid'};\nerror_log {tmp / 'error.log'};\nevents {{}}\n"
        f"http {{\n  client_body_temp_path {tmp}/body;\n  proxy_temp_path {tmp}/proxy;\n"
        f"  fastcgi_temp_path {tmp}/fcgi;\n  uwsgi_temp_path {tmp}/uwsgi;\n"
        f"  scgi_temp_path {tmp}/scgi;\n  include {site};\n}}\n"
    )
    return main


def _nginx(*args: str) -> subprocess.CompletedProcess:
    assert Path(NGINX).exists(), (
        f"{NGINX} is missing: scripts/test.sh installs Debian's nginx (apt-get install nginx)"
    )
    return subprocess.run([NGINX, *args], capture_output=True, text=True, timeout=30)


def test_nginx_accepts_the_configuration(tmp_path):
    main = _nginx_config(tmp_path, free_port(), [free_port(), free_port()])
    check = _nginx("-t", "-c", str(main), "-p", str(tmp_path))
    assert check.returncode == 0, check.stderr
    assert "syntax is ok" in check.stderr


def test_nginx_refuses_a_broken_configuration(tmp_path):
    main = _nginx_config(tmp_path, free_port(), [free_port()])
    site = tmp_path / "crosslink.conf"
    site.write_text(site.read_text().replace("hash $crosslink_route consistent;", "hash;"))
    assert _nginx("-t", "-c", str(main), "-p", str(tmp_path)).returncode != 0


def _server(port: int) -> subprocess.Popen:
    ARTIFACTS.mkdir(exist_ok=True)
    log = (ARTIFACTS / f"proxied-server-{port}.log").open("w")
    env = {**os.environ, "CROSSLINK_WORKERS": "1"}
    return subprocess.Popen(
        [sys.executable, "-m", "streamlit", "run", "app.py", "--server.port", str(port),
         "--server.address", "127.0.0.1"],
        cwd=ROOT, stdout=log, stderr=subprocess.STDOUT, env=env,
    )  # fmt: skip


@pytest.fixture
def proxied(tmp_path):
    """Two crosslink servers behind nginx with the repository's configuration."""
    backends = [free_port(), free_port()]
    servers = [_server(p) for p in backends]
    port = free_port()
    main = _nginx_config(tmp_path, port, backends)
    proxy = None
    try:
        for p, s in zip(backends, servers, strict=True):
            wait_healthy(p, s)
        proxy = subprocess.Popen([NGINX, "-c", str(main), "-p", str(tmp_path), "-g",
                                  "daemon off;"], stderr=subprocess.PIPE, text=True)  # fmt: skip
        deadline = time.monotonic() + 20
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{port}/_stcore/health", timeout=2)
                break
            except OSError:
                assert proxy.poll() is None, proxy.stderr.read()
                assert time.monotonic() < deadline, "nginx did not answer"
                time.sleep(0.2)
        yield port, backends, tmp_path / "access.log"
    finally:
        if proxy is not None:
            proxy.terminate()
            proxy.wait(10)
        for s in servers:
            stop(s)


async def _browse(port: int, cookie: str) -> list[str]:
    """Run Explore over the proxy's WebSocket with this browser's cookie; its errors."""
    async with websockets.connect(
        f"ws://127.0.0.1:{port}/_stcore/stream", subprotocols=["streamlit"],
        additional_headers={"Cookie": cookie}, max_size=None,
    ) as ws:  # fmt: skip
        state = BackMsg().rerun_script
        state.page_name = "explore"
        _, found, errors = await run_script(ws, state)
        if "Least MPD" not in found:
            errors.append("no Least MPD metric")
        return errors


def test_each_browser_stays_on_one_server_and_the_class_is_spread(proxied):
    port, backends, log = proxied
    browsers = 12
    cookies = []
    for _ in range(browsers):
        jar = http.cookiejar.CookieJar()
        opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(jar))
        assert opener.open(f"http://127.0.0.1:{port}/", timeout=10).status == 200
        for _ in range(3):  # the page's later requests carry the cookie
            opener.open(f"http://127.0.0.1:{port}/_stcore/health", timeout=10)
        [route] = [c for c in jar if c.name == "crosslink_route"]
        cookies.append(f"crosslink_route={route.value}")

    async def everyone():
        return await asyncio.gather(*(_browse(port, c) for c in cookies))

    # In a thread of its own: the browser tests' Playwright keeps an event loop in this one.
    with concurrent.futures.ThreadPoolExecutor(1) as thread:
        assert thread.submit(asyncio.run, everyone()).result() == [[]] * browsers

    time.sleep(0.5)  # nginx writes the log line when a connection ends
    seen = collections.defaultdict(set)
    for line in log.read_text().splitlines():
        route = re.search(r"route=(\S+)", line).group(1)
        seen[route].add(re.search(r"upstream=(\S+)", line).group(1))
    routes = [c.split("=", 1)[1] for c in cookies]
    assert all(len(seen[r]) == 1 for r in routes), {r: seen[r] for r in routes}
    used = {next(iter(seen[r])) for r in routes}
    assert used == {f"127.0.0.1:{p}" for p in backends}  # both servers took browsers
