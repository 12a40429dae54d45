"""What a run does with its output folder and when it cannot do all it was asked."""

import argparse
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from agent.cli import interrupt_message, main
from agent.cli.cosim import free_port


def _evaluate(out: Path, *extra: str) -> list[str]:
    return ["evaluate", "--policy", "keep", "--episodes", "3", "--out", str(out), *extra]


def test_a_folder_with_results_is_refused_unless_overwritten(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(_evaluate(out)) == 0
    before = (out / "episodes.jsonl").read_text()
    with pytest.raises(SystemExit) as exc:
        main(_evaluate(out, "--seed", "1"))
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "already holds 3 finished episodes" in err
    assert "--resume" in err and "--overwrite" in err
    assert (out / "episodes.jsonl").read_text() == before  # nothing lost
    assert main(_evaluate(out, "--seed", "1", "--overwrite")) == 0
    run = json.loads((out / "run.json").read_text())
    assert run["seed"] == 1 and run["stream"] == "evaluate" and run["models"] == {"keep": "none"}
    rows = json.loads((out / "summary.json").read_text())["rows"]
    assert rows[0]["episodes"] == 3 and rows[0]["model"] == "none" and rows[0]["commit"]


def _scenario(out: Path, *extra: str) -> list[str]:
    return ["scenario", "--policy", "sumo-manual", "--episodes", "1", "--out", str(out), *extra]


def test_resume_refuses_another_run_and_names_what_differs(tmp_path, capsys):
    out = tmp_path / "batch"
    assert main(_scenario(out)) == 0
    printed = capsys.readouterr().out  # a table, as make demo prints, and its table.md
    assert "| sumo-manual | 18 | 0 | 1 | " in printed
    assert printed.rstrip() == (out / "table.md").read_text().rstrip()
    with pytest.raises(SystemExit) as exc:
        main(_scenario(out, "--resume", "--seed", "9", "--sigma", "0.5"))
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "seed: 0 there, 9 now" in err and "conditions" in err
    assert main(_scenario(out, "--resume", "--episodes", "2")) == 0  # the same run, extended
    assert len((out / "episodes.jsonl").read_text().splitlines()) == 2


def test_resume_and_overwrite_together_are_refused_and_the_results_kept(tmp_path, capsys):
    out = tmp_path / "batch"
    assert main(_scenario(out)) == 0
    before = (out / "episodes.jsonl").read_text()
    for both in (["--overwrite", "--resume"], ["--resume", "--overwrite"]):
        with pytest.raises(SystemExit) as exc:
            main(_scenario(out, "--policy", "sumo-default", *both))
        err = capsys.readouterr().err
        assert exc.value.code == 2 and "give one of them" in err
        assert "--resume" in err and "--overwrite" in err
    assert (out / "episodes.jsonl").read_text() == before  # neither replaced nor resumed


def test_attaching_to_a_sumo_that_is_not_there_fails_fast_naming_the_port(tmp_path, capsys):
    port = free_port()
    t0 = time.monotonic()
    with pytest.raises(SystemExit) as exc:
        main(_scenario(tmp_path / "x", "--sumo-port", str(port)))
    assert time.monotonic() - t0 < 60  # the issue asks for about 30 s; it waits 10
    err = capsys.readouterr().err
    assert exc.value.code == 2 and f"no SUMO answered on port {port}" in err
    assert "0 finished episodes are kept" in err


def test_a_batch_that_finished_less_than_asked_exits_non_zero(tmp_path, capsys):
    """A worker killed mid-episode with no attempt left: the batch says how many finished."""
    out = tmp_path / "short"
    victim = out / "collisions" / "sumo-manual-freeway-s0-v18-g0-e0001.xml"

    def kill_when_loaded() -> None:
        deadline = time.time() + 60
        while time.time() < deadline and not victim.exists():
            time.sleep(0.01)
        for child in multiprocessing.active_children():
            os.kill(child.pid, signal.SIGKILL)

    killer = threading.Thread(target=kill_when_loaded, daemon=True)
    killer.start()
    code = main(_scenario(out, "--episodes", "2", "--max-attempts", "1"))
    killer.join()
    err = capsys.readouterr().err
    assert code == 1 and "only 1 of 2 episodes finished" in err and "--resume" in err
    assert main(_scenario(out, "--episodes", "2", "--resume")) == 0  # and it can be finished


def test_sigterm_leaves_no_temporary_folder(tmp_path):
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    env = {**os.environ, "TMPDIR": str(scratch)}
    cmd = [sys.executable, "-m", "agent.cli", *_scenario(tmp_path / "t", "--episodes", "50")]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and not (tmp_path / "t" / "collisions").exists():
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) != 0
    assert list(scratch.iterdir()) == []


def _table2(out: Path, *extra: str) -> list[str]:
    return ["table2", "--policies", "rl", "--episodes", "2", "--out", str(out), *extra]


def test_our_simulators_commands_resume_too(tmp_path, capsys):
    """evaluate, table1 and table2 finish a run as the SUMO commands do: the first episodes
    kept as they were, the rest run, another run refused naming what differs."""
    out = tmp_path / "evaluate"
    assert main(_evaluate(out)) == 0
    first = (out / "episodes.jsonl").read_text()
    assert main(_evaluate(out, "--episodes", "5", "--resume")) == 0
    lines = (out / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == 5 and "\n".join(lines[:3]) + "\n" == first
    assert json.loads((out / "summary.json").read_text())["rows"][0]["episodes"] == 5
    with pytest.raises(SystemExit) as exc:
        main(_evaluate(out, "--resume", "--seed", "4"))
    assert exc.value.code == 2 and "seed: 0 there, 4 now" in capsys.readouterr().err

    table = tmp_path / "table2"
    assert main(_table2(table)) == 0
    assert main(_table2(table, "--episodes", "3", "--resume")) == 0
    assert len((table / "episodes.jsonl").read_text().splitlines()) == 12 * 3
    assert "(3 scenarios per cell)" in (table / "table.md").read_text()
    for both in (["--resume", "--overwrite"], ["--overwrite", "--resume"]):
        with pytest.raises(SystemExit) as exc:
            main(_table2(table, *both))
        assert exc.value.code == 2 and "give one of them" in capsys.readouterr().err


def test_an_interrupted_run_names_its_folder_and_the_flag_that_finishes_it(tmp_path):
    """SIGINT (Ctrl-C) in a table: exit 130, the finished episodes kept, and --resume, which
    the command takes, finishes the run."""
    out = tmp_path / "t2"
    cmd = [sys.executable, "-m", "agent.cli", *_table2(out, "--episodes", "300")]
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        # as from a terminal: a suite started in the background (`cmd &` without job control)
        # ignores SIGINT, the child inherits that, and Python then installs no Ctrl-C handler
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.time() + 120
    episodes = out / "episodes.jsonl"
    while time.time() < deadline and not (episodes.exists() and episodes.stat().st_size):
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert f"the finished episodes are kept in {out}" in err and "with --resume" in err
    kept = len(episodes.read_text().splitlines())
    assert 0 < kept < 12 * 300
    assert main(_table2(out, "--episodes", "300", "--resume")) == 0
    assert len(episodes.read_text().splitlines()) == 12 * 300


def test_the_interrupt_message_says_what_the_command_can_do(monkeypatch):
    """A run given --overwrite is finished with --resume in its place; a command without
    --out's episodes (train, serve) and cosim's bridge, whose parent says what is kept, are
    told nothing to rerun."""
    run = argparse.Namespace(resume=False, overwrite=True, out=Path("runs/t"))
    assert "kept in runs/t" in interrupt_message(run)
    assert "with --resume in place of --overwrite" in interrupt_message(run)
    assert interrupt_message(argparse.Namespace(out=Path("m"))) == "interrupted\n"  # train
    monkeypatch.setenv("FREEWAY_PARENT", "cosim")
    assert interrupt_message(run) == "interrupted\n"
