"""What serving costs to start: ``freeway serve`` until ``/healthz`` answers, then until its
first shielded answer (``/v1/act?shield=true``: the supervisor's search compiled or loaded from
numba's cache), and what ``import service.app`` loads (modules, their files' size, the import's
time). Measures only.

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

from agent.contract import GridSpec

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


def until_answers(timeout_s: float = 60.0) -> tuple[float, float]:
    """Seconds from starting ``freeway serve`` to the first 200 from ``/healthz``, and to the
    first answer of ``/v1/act?shield=true`` asked right after it."""
    port = free_port()
    freeway = Path(sys.executable).parent / "freeway"
    start = time.perf_counter()
    proc = subprocess.Popen(
        [str(freeway), "serve", "--port", str(port)],
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    url = f"http://127.0.0.1:{port}"
    try:
        while time.perf_counter() - start < timeout_s:
            try:
                with urllib.request.urlopen(f"{url}/healthz", timeout=1) as r:
                    if r.status == 200:
                        break
            except OSError:
                time.sleep(0.02)
        else:
            raise RuntimeError(f"freeway serve did not answer /healthz within {timeout_s:g} s")
        healthy = time.perf_counter() - start
        body = json.dumps({"grid": [0.0] * GridSpec().size}).encode()
        ask = urllib.request.Request(
            f"{url}/v1/act?shield=true", body, {"content-type": "application/json"}
        )
        with urllib.request.urlopen(ask, timeout=timeout_s) as r:
            answer = json.loads(r.read())
        if "proposed" not in answer:  # only a shielded answer says what the network proposed
            raise RuntimeError(f"/v1/act?shield=true did not answer as the supervisor: {answer}")
        return healthy, time.perf_counter() - start
    finally:
        proc.terminate()
        proc.wait(10)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=3)
    args = p.parse_args()
    runs = [until_answers() for _ in range(args.runs)]
    out = subprocess.run(
        [sys.executable, "-c", _IMPORTS], cwd=REPO, capture_output=True, text=True, check=True
    )
    imports = json.loads(out.stdout)
    print("| what | figure |\n| --- | --- |")
    for i, what in enumerate(("`/healthz` answers", "its first `/v1/act?shield=true` answer")):
        print(f"| `freeway serve` until {what} (s) | {', '.join(f'{r[i]:.2f}' for r in runs)} |")
    print(f"| `import service.app` (s) | {imports['seconds']:.2f} |")
    print(f"| modules loaded by `import service.app` | {imports['modules']:,} |")
    print(f"| their files' sizes (MB) | {imports['bytes'] / 1e6:.1f} |")


if __name__ == "__main__":
    main()
