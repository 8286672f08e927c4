"""Extension points for plugins beyond the pipeline's stages: map readers, exporters, sub-commands."""

import argparse
import json
from pathlib import Path

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from selros_core import OccupancyMap, SelrosError, use_registry
from selros_core.cli import main
from selros_core.hookspecs import hookimpl
from selros_core.interfaces import Command, Exporter, MapReader
from selros_core.mapio import load_map
from selros_core.outputs import semantic_document
from selros_core.registry import PluginSpec, Registry

from core_fixtures import TEST_RECIPE, registry_with_test_plugins, two_rooms_with_sofa


def write_grid_text(path: Path, free: np.ndarray, layer: str = "floor") -> None:
    """The test map format: a header line 'layer NAME', then one line per row, '.' free and '#' occupied."""
    rows = ["".join("." if cell else "#" for cell in row) for row in free]
    path.write_text(f"layer {layer}\n" + "\n".join(rows) + "\n")


class GridTextReader(MapReader):
    """Reads the test's text grids; the layer to read is a parameter (as a bag's topic is)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        topic: str = "floor"

    def read(self, path: Path) -> OccupancyMap:
        if path.is_dir():
            path = path / "grid.txt"
        header, *rows = path.read_text().splitlines()
        if header != f"layer {self.params.topic}":
            raise SelrosError(f"{path} has no layer {self.params.topic!r}")
        free = np.array([[ch == "." for ch in row] for row in rows])
        return OccupancyMap.from_free(free, resolution=0.05)


class SummaryExporter(Exporter):
    """Writes the room labels of a run as JSON."""

    def check(self, path: Path) -> None:
        if path.suffix != ".json":
            raise SelrosError(f"--summary {path} must be a .json file")

    def export(self, result, path: Path) -> None:
        path.write_text(json.dumps([room["label"] for room in semantic_document(result)["rooms"]]))


class GreetCommand(Command):
    """Says hello (a plugin sub-command)."""

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("--name", required=True)

    def run(self, args: argparse.Namespace) -> None:
        if args.name == "nobody":
            raise SelrosError("--name must name somebody")
        print(f"hello {args.name}")


@pytest.fixture
def extended():
    """A fresh process-wide registry with the core's plugins, the in-test stages and the extensions above."""
    registry = registry_with_test_plugins(
        ("map-reader", ".grid", GridTextReader), ("map-reader", "grid.txt", GridTextReader),
        ("exporter", "summary", SummaryExporter), ("command", "greet", GreetCommand),
        ("command", "run", GreetCommand))  # a core command's name: the core command keeps it
    with use_registry(registry):
        yield registry


def test_map_reader_found_by_suffix_and_by_a_file_a_folder_holds(tmp_path, extended):
    free = two_rooms_with_sofa()
    write_grid_text(tmp_path / "home.grid", free)
    assert (load_map(tmp_path / "home.grid").free == free).all()
    folder = tmp_path / "recording"
    folder.mkdir()
    write_grid_text(folder / "grid.txt", free)
    assert (load_map(folder).free == free).all()


def test_reader_options_are_validated_and_refused_for_core_formats(tmp_path, extended):
    write_grid_text(tmp_path / "home.grid", two_rooms_with_sofa())
    with pytest.raises(SelrosError, match="has no layer 'walls'"):
        load_map(tmp_path / "home.grid", options={"topic": "walls"})
    with pytest.raises(SelrosError, match="map reader.stamp: unknown key; valid keys: topic"):
        load_map(tmp_path / "home.grid", options={"stamp": 3})
    with pytest.raises(SelrosError, match="--resolution applies to images only"):
        load_map(tmp_path / "home.grid", resolution=0.05)
    with pytest.raises(SelrosError, match="topic applies to files a map-reader plugin reads"):
        load_map(tmp_path / "map.png", resolution=0.05, options={"topic": "/map"})


def test_segment_command_reads_through_the_map_reader_with_topic(tmp_path, extended, capsys):
    grid = tmp_path / "home.grid"
    write_grid_text(grid, two_rooms_with_sofa(), layer="/map")
    out = tmp_path / "labels.png"
    assert main(["segment", str(grid), "--topic", "/map", "--algorithm", "test-components", "--out", str(out)]) == 0
    assert out.exists() and "segments" in capsys.readouterr().out
    assert main(["segment", str(grid), "--algorithm", "test-components", "--out", str(out)]) == 2
    assert "has no layer 'floor'" in capsys.readouterr().err


def test_exporter_is_an_option_of_run_and_checked_before_any_work(tmp_path, extended, capsys):
    recipe = tmp_path / "tiny.yaml"
    recipe.write_text(TEST_RECIPE)
    summary = tmp_path / "rooms.json"
    assert main(["run", str(recipe), "--out", str(tmp_path / "out"), "--summary", str(summary)]) == 0
    rooms = json.loads((tmp_path / "out" / "semantic.json").read_text())["rooms"]
    assert json.loads(summary.read_text()) == [room["label"] for room in rooms] and rooms
    capsys.readouterr()
    assert main(["run", str(recipe), "--out", str(tmp_path / "out2"), "--summary", str(tmp_path / "x.txt")]) == 2
    assert "must be a .json file" in capsys.readouterr().err
    assert not (tmp_path / "out2").exists()


def test_plugin_command_parses_its_own_arguments(extended, capsys):
    assert main(["greet", "--name", "robot"]) == 0
    assert capsys.readouterr().out == "hello robot\n"
    assert main(["greet", "--name", "nobody"]) == 2
    assert "--name must name somebody" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["greet"])
    assert "the following arguments are required: --name" in capsys.readouterr().err


def test_core_commands_keep_their_names_and_reject_unknown_arguments(tmp_path, extended, capsys):
    with pytest.raises(SystemExit):
        main(["run", "--name", "robot"])
    out, err = capsys.readouterr()
    assert "hello" not in out and "unrecognized arguments: --name" in err
    with pytest.raises(SystemExit):
        main(["plugins", "--bogus"])
    assert "unrecognized arguments: --bogus" in capsys.readouterr().err


def test_listing_and_help_never_import_plugin_targets(capsys):
    registry = Registry(load_entry_points=False)
    registry.register(type("Lazy", (), {"selros_plugins": staticmethod(_lazy_specs)})(), "lazy-dist")
    with use_registry(registry):
        assert main(["plugins"]) == 0
        listing = capsys.readouterr().out
        assert "map-reader:" in listing and ".never" in listing and "ghost" in listing
        with pytest.raises(SystemExit):
            main(["--help"])
        assert "ghost" in capsys.readouterr().out
        assert main(["ghost"]) == 2
        assert "failed to import no_such_module_abc:Ghost" in capsys.readouterr().err


@hookimpl
def _lazy_specs():
    return [PluginSpec("command", "ghost", "no_such_module_abc:Ghost", "a command whose module is missing"),
            PluginSpec("map-reader", ".never", "no_such_module_abc:Reader", "never imported by listing"),
            PluginSpec("exporter", "nowhere", "no_such_module_abc:Exporter", "never imported by listing")]

