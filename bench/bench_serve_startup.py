"""What serving costs to start: ``freeway serve`` until ``/healthz`` answers, and what
``import service.app`` loads (modules, their files' size, the import's time). Measures only.

    .venv/bin/python bench/bench_serve_startup.py --runs 3
"""

import argparse
import json
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

_IMPORTS = """
import json, os, sys, time
t = time.perf_counter()
import service.app
elapsed = time.perf_counter() - t
files = {getattr(m, "__file__", None) for m in list(sys.modules.values())}
size = sum(os.path.getsize(f) for f in files if f and os.path.exists(f))
print(json.dumps({"seconds": elapsed, "modules": len(sys.modules), "bytes": size}))
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def until_healthy(timeout_s: float = 60.0) -> float:
    """Seconds from starting ``freeway serve`` to the first 200 from ``/healthz``."""
    port = free_port()
    freeway = Path(sys.executable).parent / "freeway"
    start = time.perf_counter()
    proc = subprocess.Popen(
        [str(freeway), "serve", "--port", str(port)],
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        while time.perf_counter() - start < timeout_s:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=1) as r:
                    if r.status == 200:
                        return time.perf_counter() - start
            except OSError:
                time.sleep(0.02)
        raise RuntimeError(f"freeway serve did not answer /healthz within {timeout_s:g} s")
    finally:
        proc.terminate()
        proc.wait(10)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=3)
    args = p.parse_args()
    ready = [until_healthy() for _ in range(args.runs)]
    out = subprocess.run(
        [sys.executable, "-c", _IMPORTS], cwd=REPO, capture_output=True, text=True, check=True
    )
    imports = json.loads(out.stdout)
    print("| what | figure |\n| --- | --- |")
    print(
        f"| `freeway serve` until `/healthz` answers (s) | {', '.join(f'{t:.2f}' for t in ready)} |"
    )
    print(f"| `import service.app` (s) | {imports['seconds']:.2f} |")
    print(f"| modules loaded by `import service.app` | {imports['modules']:,} |")
    print(f"| their files' sizes (MB) | {imports['bytes'] / 1e6:.1f} |")


if __name__ == "__main__":
    main()
