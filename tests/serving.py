"""`touchline serve` as the crash test and the benchmarks run it: started with an environment, answered once its
health check does."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import httpx

EXE = str(Path(sys.executable).with_name("touchline"))


def start_server(env: dict, port: int, stderr=subprocess.DEVNULL, timeout: float = 30.0) -> subprocess.Popen:
    server = subprocess.Popen(
        [EXE, "serve", "--port", str(port), "--log-level", "warning"], env=env, stdout=subprocess.DEVNULL, stderr=stderr
    )
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"http://127.0.0.1:{port}/api/health", timeout=2).status_code == 200:
                return server
        except httpx.TransportError:
            time.sleep(0.05)
    server.kill()
    raise RuntimeError("touchline serve did not answer its health check")
