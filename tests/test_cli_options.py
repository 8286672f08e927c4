"""``selros plugins --params`` and global options after the sub-command."""

import json

import pytest

from selros_core import Command, __version__
from selros_core.cli import _build_parser, main
from selros_core.registry import default_registry


def test_params_of_a_plugin_show_types_defaults_bounds_and_descriptions(test_plugins, capsys):
    assert main(["plugins", "--params", "test-components"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0].startswith("segmenter test-components (in-process, core_fixtures:ComponentSegmenter)")
    assert "  erosion_px: int, default 6" in out

    assert main(["plugins", "--params", "backend/offline", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["distribution"] == "selros-semantic"
    rows = {row["name"]: row for row in report["params"]}
    assert rows["evidence_scale"]["type"] == "float" and rows["evidence_scale"]["bounds"] == ["> 0"]
    assert rows["discount_from_share"]["bounds"] == [">= 0", "<= 1"]
    assert "share of a home's segments" in rows["discount_from_share"]["description"]


def test_params_of_an_ambiguous_or_unknown_name_is_one_clear_error(capsys):
    assert main(["plugins", "--params", "procthor"]) == 2
    assert "write one of dataset/procthor, environment/procthor" in capsys.readouterr().err
    assert main(["plugins", "--params", "segmenter/nothing"]) == 2
    assert "unknown segmenter plugin 'nothing'" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--verbose", "metrics", "a", "b"], ["metrics", "a", "b", "-v"],
                                  ["metrics", "--verbose", "a", "b"], ["-v", "plugins", "--verbose"]])
def test_verbose_before_or_after_the_sub_command(argv):
    assert _build_parser().parse_args(argv).verbose is True


def test_without_verbose_it_stays_off():
    assert _build_parser().parse_args(["plugins"]).verbose is False


def test_version_after_the_sub_command(capsys):
    with pytest.raises(SystemExit) as exit_status:
        main(["plugins", "--version"])
    assert exit_status.value.code == 0
    assert capsys.readouterr().out.strip() == f"selros {__version__}"


class FailingCommand(Command):
    """A plugin sub-command that fails with an internal error, and says what it was given."""

    def add_arguments(self, parser):
        parser.add_argument("--times", type=int, default=1)

    def run(self, args):
        print(f"times {args.times}")
        raise RuntimeError("a bug in the plugin")


@pytest.fixture
def failing_command():
    registry = default_registry()
    registry.add("command", "test-failing", FailingCommand)
    return registry


def test_verbose_after_a_plugin_command_is_the_core_option(failing_command, capsys):
    assert main(["test-failing", "--times", "2"]) == 1  # internal error, no traceback
    assert "times 2" in capsys.readouterr().out
    with pytest.raises(RuntimeError, match="a bug in the plugin"):  # --verbose: the traceback
        main(["test-failing", "--times", "3", "--verbose"])
    assert "times 3" in capsys.readouterr().out  # the plugin's parser never saw --verbose
