"""A real `heavylift serve` process on a free loopback port."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def heavylift_command() -> list[str]:
    script = Path(sys.executable).with_name("heavylift")
    return [str(script)] if script.exists() else [sys.executable, "-m", "app.cli"]


@pytest.fixture
def live_server(database_url, tmp_path):
    """Base URL of a started server on the test database; stopped after the test."""
    port = free_port()
    log = open(tmp_path / "server.log", "w")
    env = {**os.environ, "HEAVYLIFT_API_TOKEN": ""}
    process = subprocess.Popen(
        [*heavylift_command(), "serve", "--port", str(port), "--database-url", database_url,
         "--log-level", "warning"],
        stdout=log, stderr=subprocess.STDOUT, env=env,
    )
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while True:
        try:
            if httpx.get(f"{base}/api/v1/health", timeout=1).status_code == 200:
                break
        except httpx.TransportError:
            pass
        if process.poll() is not None or time.monotonic() > deadline:
            process.kill()
            raise RuntimeError((tmp_path / "server.log").read_text())
        time.sleep(0.1)
    yield base
    process.terminate()
    try:
        process.wait(timeout=15)
    except subprocess.TimeoutExpired:
        process.kill()
    log.close()
