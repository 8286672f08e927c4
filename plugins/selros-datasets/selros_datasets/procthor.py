"""``procthor:PATH``: real ProcTHOR houses from a JSON / JSONL / JSONL.gz file or a folder of them.

Houses are read with the ProcTHOR reader of selros-environments (no AI2-THOR needed).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from selros_core import DatasetReader, Scene, SelrosError

HOUSE_SUFFIXES = (".json", ".jsonl", ".jsonl.gz")


def _reader():
    try:
        from selros_environments import procthor
    except ImportError as error:
        raise SelrosError("the procthor dataset needs the ProcTHOR reader of the selros-environments distribution "
                          f"(pip install plugins/selros-environments); importing it failed: {error}") from None
    return procthor


def house_files(location: str | Path) -> list[Path]:
    """The house files of a location: the file itself, or the .json / .jsonl / .jsonl.gz files of a folder."""
    path = Path(location)
    if not path.exists():
        raise SelrosError(f"ProcTHOR dataset {path} does not exist; give a .json, .jsonl or .jsonl.gz file "
                          "or a folder of them")
    if path.is_file():
        if not path.name.endswith(HOUSE_SUFFIXES):
            raise SelrosError(f"{path} is not a ProcTHOR house file; expected .json, .jsonl or .jsonl.gz")
        return [path]
    if not path.is_dir():
        raise SelrosError(f"ProcTHOR dataset {path} is neither a file nor a folder (a pipe or device); give a "
                          ".json, .jsonl or .jsonl.gz file or a folder of them")
    files = sorted(p for p in path.iterdir() if p.is_file() and p.name.endswith(HOUSE_SUFFIXES))
    if not files:
        raise SelrosError(f"{path} holds no .json, .jsonl or .jsonl.gz house file")
    return files


def procthor_house_ids(location: str | Path) -> list[str]:
    """Ids of every house: the file stem for a JSON file, ``<stem>-<line index>`` for JSONL.

    A JSONL line that is not a house keeps its id; loading it fails with the reason, so an
    evaluation reports that house and scores the others.
    """
    ids: list[str] = []
    for path in house_files(location):
        for house_id, _ in _reader().iter_houses(path, on_bad_line=lambda house_id, _: ids.append(house_id)):
            ids.append(house_id)
    if not ids:
        raise SelrosError(f"{location} holds no ProcTHOR house")
    return ids


def find_house(location: str | Path, home_id: str) -> dict[str, Any]:
    """The parsed house with this id (reads the files up to that house)."""
    bad_lines: dict[str, SelrosError] = {}
    for path in house_files(location):
        for house_id, house in _reader().iter_houses(path, on_bad_line=bad_lines.__setitem__):
            if house_id == home_id:
                return house
        if home_id in bad_lines:
            raise bad_lines[home_id]
    raise SelrosError(f"house {home_id!r} is not in {location}; ids are <file stem> for a .json file and "
                      "<file stem>-<line index from 0> for a .jsonl(.gz) file")


class ProcthorHouses(DatasetReader):
    """Every house of ProcTHOR JSON / JSONL / JSONL.gz files."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        resolution: float = Field(0.02, gt=0, description="metres per pixel of the maps (the paper uses 0.02)")
        wall_thickness: float = Field(0.1, gt=0, description="walls are drawn this thick, in metres")
        robot_height: float = Field(0.5, gt=0, description="objects whose underside is higher than this (metres) "
                                    "are not obstacles")
        asset_database: str = Field("", description="asset-database.json to use; default: the installed procthor "
                                    "package's")

    def __init__(self, params: BaseModel | None = None) -> None:
        super().__init__(params)
        self._assets = None

    def home_ids(self, location: str) -> list[str]:
        return procthor_house_ids(location)

    def load(self, location: str, home_id: str) -> Scene:
        reader = _reader()
        if self._assets is None:
            self._assets = reader.load_asset_database(self.params.asset_database or None)
        p = self.params
        return reader.house_to_scene(find_house(location, home_id), resolution=p.resolution, house_id=home_id,
                                     wall_thickness=p.wall_thickness, robot_height=p.robot_height,
                                     assets=self._assets)
