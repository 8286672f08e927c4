"""Reader of a folder of map + ground-truth PNG pairs (the layout of Bormann et al.'s floor plans).

A folder holds, per map ``NAME``: ``NAME.png`` (the empty map), optionally
``NAME_furnitures.png`` (the same with furniture drawn in) and
``NAME_gt_segmentation.png`` (rooms are the white regions separated by black lines).
Images are read as grey; free space is grey above a threshold (250).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from selros_core import DatasetReader, GroundTruth, OccupancyMap, Scene, SelrosError
from selros_core.mapio import rooms_from_white

from .release import read_image

GT_SUFFIX = "_gt_segmentation"
FURNISHED_SUFFIX = "_furnitures"


def _map_names(directory: Path) -> list[str]:
    return sorted(p.name[: -len(GT_SUFFIX + ".png")] for p in directory.glob(f"*{GT_SUFFIX}.png")
                  if (directory / (p.name[: -len(GT_SUFFIX + ".png")] + ".png")).is_file())


def map_folder_home_ids(directory: str | Path, maps: str = "plain") -> list[str]:
    """Ids of the maps of a folder: ``NAME`` (plain maps) and / or ``NAME_furnitures`` (furnished maps)."""
    directory = Path(directory)
    if not directory.exists():
        raise SelrosError(f"dataset directory {directory} does not exist")
    if not directory.is_dir():
        raise SelrosError(f"{directory} is not a directory; the map-folder dataset is a directory of "
                          f"NAME.png + NAME{GT_SUFFIX}.png pairs")
    names = _map_names(directory)
    ids = []
    if maps in ("plain", "both"):
        ids += names
    if maps in ("furnished", "both"):
        ids += [name + FURNISHED_SUFFIX for name in names if (directory / f"{name}{FURNISHED_SUFFIX}.png").is_file()]
    if not ids:
        wanted = f"NAME{FURNISHED_SUFFIX}.png + " if maps == "furnished" else ""
        raise SelrosError(f"{directory} holds no map with ground truth; the map-folder dataset needs "
                          f"NAME.png, {wanted}NAME{GT_SUFFIX}.png files")
    return sorted(ids)


def read_map_folder_home(directory: str | Path, home_id: str, resolution: float = 0.05, free_grey: int = 250,
                         min_room_area_m2: float = 1.0, maps: str = "both") -> Scene:
    """Read one map of a map folder with its ground truth.

    Parameters
    ----------
    directory : the folder
    home_id : ``NAME`` or ``NAME_furnitures``
    resolution : metres per pixel
    free_grey : grey value above which a pixel is free (map) or a room pixel (ground truth)
    min_room_area_m2 : ground-truth components smaller than this are drawing noise
    maps : which ids are valid: ``plain``, ``furnished`` or ``both``

    Returns
    -------
    Scene with ``map`` and ``ground_truth`` (rooms without types); ``meta["source"]``
    is the map image.
    """
    directory = Path(directory)
    known = map_folder_home_ids(directory, maps)
    if home_id not in known:
        raise SelrosError(f"map {home_id!r} is not in {directory}; its maps are {', '.join(known)}")
    name = home_id if home_id in _map_names(directory) else home_id[: -len(FURNISHED_SUFFIX)]
    map_path = directory / f"{home_id}.png"
    gt_path = directory / f"{name}{GT_SUFFIX}.png"
    grey = read_image(map_path, "map", colour=False)
    free = grey > free_grey
    if not free.any():
        raise SelrosError(f"map {map_path} has no free space (no pixel brighter than grey {free_grey})")
    gt_grey = read_image(gt_path, "ground truth", colour=False)
    if gt_grey.shape != grey.shape:
        raise SelrosError(f"ground truth {gt_path} is {gt_grey.shape[1]}x{gt_grey.shape[0]} pixels but the map "
                          f"{map_path} is {grey.shape[1]}x{grey.shape[0]}; they must have the same size")
    min_pixels = max(1, int(round(min_room_area_m2 / resolution ** 2)))
    labels = rooms_from_white(gt_grey, free_grey, min_pixels)
    skipped = []
    ground_truth = None
    if labels.any():
        ground_truth = GroundTruth(labels=labels)
    else:
        skipped.append(f"ground truth {gt_path} has no room (no white region of at least {min_room_area_m2} m²)")
    return Scene(id=home_id, map=OccupancyMap.from_free(free, resolution), ground_truth=ground_truth,
                 skipped=skipped, meta={"source": str(map_path), "ground_truth": str(gt_path)})


class MapFolderReader(DatasetReader):
    """A folder of map + ground-truth PNG pairs (NAME.png, NAME_furnitures.png, NAME_gt_segmentation.png)."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        resolution: float = Field(0.05, gt=0, description="metres per pixel of the images")
        free_grey: int = Field(250, ge=0, le=254, description="grey value above which a pixel is free")
        min_room_area_m2: float = Field(1.0, ge=0, description="ground-truth regions smaller than this are noise")
        maps: Literal["plain", "furnished", "both"] = Field(
            "plain", description="evaluate the empty maps (NAME), the furnished ones (NAME_furnitures) or both")

    def home_ids(self, location: str) -> list[str]:
        return map_folder_home_ids(location, self.params.maps)

    def load(self, location: str, home_id: str) -> Scene:
        p = self.params
        return read_map_folder_home(location, home_id, p.resolution, p.free_grey, p.min_room_area_m2, p.maps)
