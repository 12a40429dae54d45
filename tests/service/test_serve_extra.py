"""``pip install .[serve]``'s list is enough to serve: ``freeway serve``, run in a process where
every other installed distribution (torch, SUMO, gymnasium, ...) cannot be imported, loads the
shipped models and answers /v1 and /v2 over a real socket."""

import json
import re
import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _name(requirement: str) -> str:
    return re.split(r"[\s<>=!~;\[(]", requirement.strip(), maxsplit=1)[0].lower().replace("_", "-")


def serve_closure() -> set[str]:
    """The serve extra's distributions and, transitively, what they require (no extras)."""
    extra = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    todo = [_name(r) for r in extra["optional-dependencies"]["serve"]]
    seen: set[str] = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        try:
            requires = metadata.requires(name) or []
        except metadata.PackageNotFoundError:
            continue  # not installed here (uvloop on Windows, say)
        todo += [_name(r) for r in requires if "extra ==" not in r and "extra==" not in r]
    return seen


def test_the_serve_extra_is_what_the_service_needs():
    providers = metadata.packages_distributions()
    allowed = sorted(
        module
        for module, dists in providers.items()
        if any(_name(d) in serve_closure() for d in dists)
    )
    assert "torch" not in allowed and "gymnasium" not in allowed and "traci" not in allowed
    script = f"""
import importlib.abc, json, os, sys, threading, time, urllib.request
ALLOWED = set({allowed!r}) | set(sys.stdlib_module_names) | {{"agent", "service"}}
class Blocked(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        top = name.split(".")[0]
        if top not in ALLOWED and top not in sys.modules and not top.startswith("_"):
            raise ModuleNotFoundError(f"{{name}} is not in the serve extra", name=name)
sys.meta_path.insert(0, Blocked())
import socket
from agent.cli import main
with socket.socket() as s:
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
# freeway serve itself, as the image would run it (uvicorn installs no signal handlers off the
# main thread)
threading.Thread(target=main, args=(["serve", "--port", str(port)],), daemon=True).start()
url = "http://127.0.0.1:%d" % port
deadline = time.monotonic() + 60
while True:
    try:
        urllib.request.urlopen(url + "/healthz")
        break
    except OSError:
        assert time.monotonic() < deadline, "freeway serve did not start"
        time.sleep(0.05)
def post(path, body):
    request = urllib.request.Request(url + path, json.dumps(body).encode(), method="POST")
    return json.load(urllib.request.urlopen(request))
act = post("/v1/act?model=sumo", {{"grid": [0.0] * 525}})
infer = post("/v2/models/freeway/infer", {{"inputs": [
    {{"name": "grid", "shape": [1, 525], "datatype": "FP32", "data": [0.0] * 525}}]}})
models = json.load(urllib.request.urlopen(url + "/v1/models"))
import agent
try:  # gymnasium is installed here, and blocked: as where it is not
    import gymnasium
    gym = True
except ModuleNotFoundError:
    gym = False
heavy = [m for m in ("torch", "gymnasium", "traci", "libsumo") if m in sys.modules]
print(json.dumps({{"act": act, "infer": infer, "models": models, "gym": gym, "heavy": heavy}}))
sys.stdout.flush()
os._exit(0)
"""
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, cwd=REPO, timeout=120
    )
    assert done.returncode == 0, done.stderr[-3000:]
    answer = json.loads(done.stdout.strip().splitlines()[-1])
    assert answer["heavy"] == [] and answer["gym"] is False  # gymnasium was there, and blocked
    assert [m["name"] for m in answer["models"]["models"]] == ["freeway", "sumo"]
    assert answer["act"]["name"] and len(answer["act"]["q_values"]) == 7
    assert [o["name"] for o in answer["infer"]["outputs"]] == ["action", "q_values", "feasible"]
