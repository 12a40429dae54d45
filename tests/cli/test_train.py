"""``freeway train``'s flags and ``--config`` file: the shipped models' commands still mean what
they recorded, the file sets what no flag does, and a bad setting exits 2 naming it."""

import shlex
import subprocess
import sys
from dataclasses import asdict
from pathlib import Path

import pytest

from agent.cli import build_parser, main
from agent.cli.train import FLAGS, configured
from agent.policy.weights import load_weights

REPO = Path(__file__).resolve().parents[2]
SHIPPED = ("models/freeway/model.pt", "models/freeway/tuned/model.pt", "models/sumo/model.pt")
#: Stage 1, which stage 2 and SUMO's fine-tune start from (stage 2 named a copy elsewhere).
STAGE_1 = REPO / "models/freeway/model.pt"


def _recorded(model: str) -> tuple[list[str], dict]:
    meta = load_weights(REPO / model).meta  # the .npz export: no torch
    freeway, train, *argv = shlex.split(meta["command"])
    assert (freeway, train) == ("freeway", "train")
    return argv, meta["train_config"]


def _parse(argv: list[str]):
    return build_parser(["train"]).parse_args(["train", *argv])


def _flags_of(argv: list[str]) -> set[str]:
    return {a.split("=")[0] for a in argv if a.startswith("--")}


def _common(now: dict, then: dict) -> dict:
    """``now``'s settings that ``then`` records too (older runs lack newer settings, and
    recorded some since removed)."""
    out = {k: v for k, v in now.items() if k in then and k != "learner"}
    out["learner"] = {k: v for k, v in now["learner"].items() if k in then["learner"]}
    return out


@pytest.mark.parametrize("model", SHIPPED)
def test_the_shipped_models_commands_parse_to_the_settings_they_recorded(model, tmp_path):
    argv, recorded = _recorded(model)
    at = {flag: i + 1 for i, flag in enumerate(argv) if flag in ("--out", "--init")}
    argv[at["--out"]] = str(tmp_path)  # the folders they wrote to were on the training machine
    if "--init" in at:
        assert argv[at["--init"]].endswith("models/freeway/model.pt")
        argv[at["--init"]] = str(STAGE_1)
    settings = asdict(configured(_parse(argv)))
    settings["conditions"] = [list(c) for c in settings["conditions"]]  # JSON has no tuples
    if "--init" in at:
        assert settings.pop("init_model") == str(STAGE_1)
        assert recorded.pop("init_model").endswith("models/freeway/model.pt")
    now, then = _common(settings, recorded), _common(recorded, settings)
    assert now == then and len(now) >= 20 and len(now["learner"]) >= 10


def test_the_flags_are_those_of_the_shipped_models_commands():
    used = set().union(*(_flags_of(_recorded(m)[0]) for m in SHIPPED))
    assert set(FLAGS) | {"--out"} == used
    parser = build_parser(["train"])
    (train,) = (a.choices["train"] for a in parser._actions if hasattr(a, "choices") and a.choices)
    options = {s for a in train._actions for s in a.option_strings if s.startswith("--")}
    assert options - {"--help", "--config"} == used and len(used) <= 20


def test_a_config_file_sets_what_no_flag_does_and_a_flag_goes_over_it(tmp_path):
    config = tmp_path / "run.toml"
    config.write_text(
        'sim = "sumo"\nper_alpha = 0.0\nseed = 4\nconditions = [[1, 0.05]]\n'
        "[learner]\naction_gap = 0.5\ngamma = 0.9\n"
    )
    cfg = configured(_parse(["--config", str(config), "--seed", "7", "--gamma", "0.97"]))
    assert (cfg.sim, cfg.per_alpha, cfg.conditions) == ("sumo", 0.0, ((1.0, 0.05),))
    assert (cfg.seed, cfg.learner.gamma, cfg.learner.action_gap) == (7, 0.97, 0.5)
    assert cfg.learner.mirror is False  # left out: off where the traffic is not symmetric
    assert configured(_parse([])).learner.mirror is True


def test_every_committed_config_file_reads():
    files = sorted((REPO / "configs" / "training").glob("*.toml"))
    assert files
    documented = (REPO / "docs" / "training.md").read_text()
    for file in files:
        configured(_parse(["--config", str(file)]))
        assert f"configs/training/{file.name}" in documented, file.name


@pytest.mark.parametrize(
    "text,message",
    [
        ("per_alfa = 0.5", "run.toml: per_alfa: unknown key; TrainConfig's keys are sim,"),
        ("[learner]\ngama = 0.9", "run.toml: learner.gama: unknown key; LearnerConfig's keys"),
        ("per_alpha = 2.0", "run.toml: per_alpha: must be in [0, 1], got 2.0"),
        ("num_envs = 0", "run.toml: num_envs: must be >= 1, got 0"),
        ('num_envs = "many"', "run.toml: num_envs: expected an integer, got 'many'"),
        ("keep_checkpoints = 1", "run.toml: keep_checkpoints: expected true or false, got 1"),
        ("conditions = [[2, 1.5]]", "run.toml: conditions: [2.0, 1.5]: the interval must be"),
        ("[learner]\naction_gap = 1.0", "run.toml: learner.action_gap: must be in [0, 1), got 1.0"),
        ("learner = 3", "run.toml: learner: expected a table of LearnerConfig's keys"),
        ('sim = "sumo"\n[learner]\nmirror = true', "learner.mirror with sim sumo: mirrored"),
        ('ray = "auto"', "ray with sim freeway: our simulator steps its envs in one numpy"),
        ("seed = ", "run.toml: not TOML"),
    ],
)
def test_a_bad_config_file_exits_2_naming_the_file_and_the_key(text, message, tmp_path, capsys):
    config = tmp_path / "run.toml"
    config.write_text(text)
    with pytest.raises(SystemExit) as exc:
        main(["train", "--config", str(config), "--out", str(tmp_path / "out")])
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_a_bad_init_names_the_flag_without_a_traceback(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "agent.cli", "train", "--init", str(tmp_path / "none.pt")],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "freeway train: error: --init: checkpoint" in done.stderr
