"""``generated:COUNT``: homes of the embedded home simulator (selros-environments), one per seed."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from selros_core import DatasetReader, Scene, SelrosError
from selros_core.limits import limit, over_limit


def _simulator():
    try:
        from selros_environments.simulator import generate_home
    except ImportError as error:
        raise SelrosError("the generated dataset needs the home simulator of the selros-environments distribution "
                          f"(pip install plugins/selros-environments); importing it failed: {error}") from None
    return generate_home


def home_count(scheme: str, location: str, example: int) -> int:
    """The COUNT of a ``SCHEME:COUNT`` dataset spec, checked against the homes limit.

    Raises
    ------
    SelrosError
        If COUNT is not a whole number of at least 1, or exceeds the limit.
    """
    try:
        count = int(location) if len(str(location).strip()) <= 18 else 0
    except ValueError:
        count = 0
    if count < 1 or str(location).strip() != str(count):
        shown = location if len(str(location)) <= 30 else f"{str(location)[:27]}..."
        raise SelrosError(f"{scheme}:{shown} is not a number of homes; use {scheme}:COUNT with a whole "
                          f"number of at least 1, e.g. {scheme}:{example}")
    if count > limit("homes"):
        raise over_limit("homes", f"{scheme}:{count} asks for {count:,} homes")
    return count


def generated_home_ids(location: str, seed: int = 0) -> list[str]:
    """Ids of ``COUNT`` generated homes: their seeds ``seed .. seed + COUNT - 1``, zero-padded to one width."""
    count = home_count("generated", location, 100)
    width = len(str(seed + count - 1))
    return [f"{seed + index:0{width}d}" for index in range(count)]


class GeneratedHomes(DatasetReader):
    """COUNT furnished homes of the embedded home simulator, home ``i`` generated from seed ``seed + i``."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        seed: int = Field(0, ge=0, description="seed of the first home; home i uses seed + i")
        rooms: int | list[str] | None = Field(None, description="number of rooms (1-10) or the list of room types "
                                              "of every home; drawn from each home's seed if unset")
        resolution: float = Field(0.02, gt=0, description="metres per pixel of the maps")
        wall_thickness: float = Field(0.1, gt=0, description="wall thickness in metres")
        open_plan_probability: float = Field(0.35, ge=0, le=1, description="chance that an adjacent kitchen and "
                                             "living room are open to each other")
        furnish: bool = Field(True, description="place furniture and small objects")

    def home_ids(self, location: str) -> list[str]:
        _simulator()
        return generated_home_ids(location, self.params.seed)

    def load(self, location: str, home_id: str) -> Scene:
        if home_id not in generated_home_ids(location, self.params.seed):
            raise SelrosError(f"home {home_id!r} is not one of generated:{location} with seed {self.params.seed}")
        p = self.params
        scene = _simulator()(int(home_id), rooms=p.rooms, resolution=p.resolution, wall_thickness=p.wall_thickness,
                             open_plan_probability=p.open_plan_probability, furnish=p.furnish)
        scene.id = home_id
        return scene
