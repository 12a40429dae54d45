"""One SUMO: the binaries, libsumo, traci and sumolib of one release, and a pyarrow that libsumo
was built against (otherwise it warns at every import, in every user's output)."""

import importlib.metadata
import subprocess
import sys

import pytest

SUMO_PACKAGES = ("eclipse-sumo", "libsumo", "traci", "sumolib")


def _release(package: str) -> tuple[int, int]:
    major, minor = importlib.metadata.version(package).split(".")[:2]
    return int(major), int(minor)


def test_the_sumo_packages_are_one_release():
    releases = {package: _release(package) for package in SUMO_PACKAGES}
    assert len(set(releases.values())) == 1, releases


def test_the_sumo_binary_is_that_release():
    import sumolib

    done = subprocess.run(
        [sumolib.checkBinary("sumo"), "--version"], capture_output=True, text=True, timeout=60
    )
    major, minor = _release("libsumo")
    assert f"Eclipse SUMO sumo {major}.{minor}." in done.stdout, done.stdout[:200]


def test_libsumo_imports_without_a_pyarrow_warning():
    pytest.importorskip("pyarrow")  # only the ray extra installs it
    done = subprocess.run(
        [sys.executable, "-c", "import libsumo"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "Warning" not in done.stdout + done.stderr, done.stdout
