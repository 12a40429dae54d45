"""`freeway serve`: a missing or corrupt model is a message and exit code 2, no traceback."""

import argparse
from pathlib import Path

import pytest

import agent.cli as cli
from agent.cli import serve


def run_serve(monkeypatch: pytest.MonkeyPatch, *args: str) -> int:
    if "serve" not in cli.COMMANDS:  # until the CLI lists it
        monkeypatch.setattr(cli, "COMMANDS", (*cli.COMMANDS, "serve"))
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["serve", *args])
    return int(exit_info.value.code or 0)


def test_missing_model(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture, tmp_path: Path
) -> None:
    assert run_serve(monkeypatch, "--model", str(tmp_path / "none.pt")) == 2
    err = capsys.readouterr().err
    assert "none.pt does not exist" in err and "Traceback" not in err


def test_corrupt_model(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture, tmp_path: Path
) -> None:
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    assert run_serve(monkeypatch, "--model", str(bad)) == 2
    assert "is not a readable torch file" in capsys.readouterr().err


def test_open_host_without_key(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture, model_path: Path
) -> None:
    assert run_serve(monkeypatch, "--model", str(model_path), "--host", "0.0.0.0") == 2
    assert "not a loopback address" in capsys.readouterr().err


def test_serve_starts_uvicorn_with_the_loaded_model(
    monkeypatch: pytest.MonkeyPatch, model_path: Path
) -> None:
    seen: dict = {}
    monkeypatch.setattr("uvicorn.run", lambda app, **kw: seen.update(app=app, **kw))
    parser = argparse.ArgumentParser()
    serve.register(parser.add_subparsers())
    args = parser.parse_args(["serve", "--model", str(model_path), "--port", "8123"])
    assert args.func(args) == 0
    assert (seen["host"], seen["port"], seen["access_log"]) == ("127.0.0.1", 8123, False)
