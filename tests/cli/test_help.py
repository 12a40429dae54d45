"""``--help`` of every command shows every default (``agent.cli.DefaultsHelpFormatter``)."""

import argparse
import subprocess
import sys
from collections.abc import Iterator

from agent.cli import Parser, _shows_default, build_parser


def _parsers(parser: argparse.ArgumentParser, name: str) -> Iterator[tuple[str, Parser]]:
    assert isinstance(parser, Parser), name  # so its formatter is ours
    yield name, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub_name, sub in action.choices.items():
                yield from _parsers(sub, f"{name} {sub_name}")


def _squeezed(text: str) -> str:
    return "".join(text.split())  # help wraps long lines, at spaces and hyphens


def test_every_command_shows_every_default() -> None:
    commands = dict(_parsers(build_parser(), "freeway"))
    assert {"freeway train", "freeway scenario", "freeway cosim compose"} <= set(commands)
    checked = 0
    for name, parser in commands.items():
        text = parser.format_help()
        assert "(default: None)" not in text, name
        for action in parser._actions:
            if not _shows_default(action):
                continue
            shown = action.help() if callable(action.help) else action.help  # one read when shown
            if "default" in (shown or "").lower():  # the help says it in its own words
                continue
            expected = f"(default: {action.default})"
            assert _squeezed(expected) in _squeezed(text), (name, action.dest, expected)
            checked += 1
    assert checked > 30


def test_train_and_scenario_help_from_the_command_line() -> None:
    def help_of(*command: str) -> str:
        done = subprocess.run(
            [sys.executable, "-m", "agent.cli", *command, "--help"],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert done.returncode == 0, done.stderr
        return _squeezed(done.stdout)

    train = help_of("train")
    for shown in (
        "--outOUT(default:runs/train)",
        "NUM_ENVSenvironmentssteppedsidebyside(default:64)",
    ):
        assert shown in train
    scenario = help_of("scenario")
    assert "--episodesEPISODES(default:100)" in scenario
    assert "--outOUT(default:runs/scenario)" in scenario


def test_version_names_the_package_and_the_commit_without_the_commands() -> None:
    code = (
        "import sys\nfrom agent.cli import main\n"
        "try:\n    main(['--version'])\nexcept SystemExit as exc:\n    code = exc.code\n"
        "print(code, 'torch' in sys.modules, 'agent.cli.train' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    printed, exited = done.stdout.splitlines()
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, timeout=10
    ).stdout.strip()
    assert printed == f"freeway 0.1.0 (commit {commit})"
    assert exited == "0 False False"  # exit 0, and neither torch nor a command module loaded
    assert "--version" in build_parser().format_help()


#: What a command loads only when it runs (gymnasium: unless ``import agent`` itself loads it).
HEAVY = ("torch", "numba", "gymnasium", "sumolib", "traci", "libsumo", "matplotlib", "ray")


def _loaded(*argv: str) -> tuple[int, set[str]]:
    """The exit code of ``freeway ARGV`` and the HEAVY modules it loaded, in a fresh Python."""
    code = (
        "import sys\nfrom agent.cli import main\n"
        "try:\n    code = main(sys.argv[1:])\nexcept SystemExit as exc:\n    code = exc.code\n"
        f"print(code, *sorted(m for m in {HEAVY!r} if m in sys.modules), file=sys.stderr)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=120
    )
    exited, *modules = done.stderr.splitlines()[-1].split()  # after the help or the refusal
    return int(exited), set(modules)


def _loaded_by_the_package() -> set[str]:
    code = f"import sys, agent\nprint(*(m for m in {HEAVY!r} if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    return set(done.stdout.split())


def test_help_loads_no_command_and_nothing_heavy() -> None:
    assert _loaded("--help") == (0, _loaded_by_the_package())
    assert not {"torch", "numba", "sumolib"} & _loaded_by_the_package()


def test_a_refused_command_loads_none_of_what_it_would_run() -> None:
    for argv, unused in (
        (["train", "--steps", "-1"], set(HEAVY)),
        (["evaluate", "--policy", "nope"], set(HEAVY)),
        (["table1", "--episodes", "0"], set(HEAVY)),
        # the SUMO wing reads the network to refuse it (sumolib), and runs nothing
        (["scenario", "--net", "missing.net.xml"], {"torch", "traci", "libsumo", "matplotlib"}),
    ):
        exited, modules = _loaded(*argv)
        assert exited == 2 and not modules & unused, (argv, modules)
