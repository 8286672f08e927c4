"""``release-like:COUNT``: generated homes given the way the SeLRoS release gives its homes.

Each home has a reachable-position map, ground truth, a segmentation S by the
project's ``vrf`` and a Detic-like LVIS list per segment (see
``selros_environments.corpus``), so the recipes written for the release
(``examples/selros_release.yaml``: no segmenter, no detector) run on it unchanged.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from selros_core import DatasetReader, Scene, SelrosError

from .generated import home_count

KINDS = ("02m", "025m")
MIXED_SMALL_EVERY = 3  # kind "mixed": every third home is of kind 025m, as 5 of the 15 dev homes are


def _corpus():
    try:
        from selros_environments import corpus
    except ImportError as error:
        raise SelrosError("the release-like dataset needs selros-environments (pip install "
                          f"plugins/selros-environments); importing it failed: {error}") from None
    return corpus


def release_like_home_ids(location: str, kind: str = "mixed") -> list[str]:
    """Ids ``KIND-INDEX`` of the ``COUNT`` homes of ``release-like:COUNT``, INDEX from 0."""
    return [f"{home_kind(kind, index)}-{index:05d}" for index in range(home_count("release-like", location, 1000))]


def home_kind(kind: str, index: int) -> str:
    """The kind of home ``index``: ``kind`` itself, or for ``mixed`` 025m for every third home and 02m otherwise."""
    if kind == "mixed":
        return "025m" if index % MIXED_SMALL_EVERY == MIXED_SMALL_EVERY - 1 else "02m"
    return kind


class ReleaseLikeHomes(DatasetReader):
    """COUNT release-like homes: reachable-position maps, our vrf's S and Detic-like lists, seeded."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        seed: int = Field(0, ge=0, description="seed of the corpus: the same seed and count give the same homes")
        kind: Literal["mixed", "02m", "025m"] = Field(
            "mixed", description="02m: like release homes 01-10; 025m: like homes 21-25 (small, noisier lists); "
            "mixed: every third home 025m")
        resolution: float = Field(0.02, gt=0, description="metres per pixel of the maps (the release: 0.02)")
        furniture_in_map: bool = Field(True, description="furniture blocks the reachable positions")
        source: Literal["simulator", "procthor", "mixed"] = Field(
            "simulator", description="homes of the simulator, ProcTHOR houses of `houses` (mirrored, turned, scaled), "
            "or both in turn")
        houses: str = Field("", description="ProcTHOR houses for source procthor / mixed: a .jsonl.gz file or a folder")
        segmenter: str = Field("vrf", description="registered segmenter that gives S")
        segmenter_params: dict[str, Any] | None = Field(
            None, description="its params (default for vrf: the kind's, chosen to match the authors' VRF)")
        models: str = Field("", description="detector models file instead of the shipped detic_like.yaml")
        overrides: dict[str, float] = Field(default_factory=dict,
                                            description="detector rates replacing the fitted ones, e.g. {own_rate: 0.5}")

    def home_ids(self, location: str) -> list[str]:
        _corpus()
        return release_like_home_ids(location, self.params.kind)

    def load(self, location: str, home_id: str) -> Scene:
        p = self.params
        kind, _, index = home_id.partition("-")
        count = home_count("release-like", location, 1000)
        if not (index.isdigit() and int(index) < count and home_id == f"{home_kind(p.kind, int(index))}-{index:0>5}"):
            raise SelrosError(f"home {home_id!r} is not one of release-like:{location} of kind {p.kind}")
        corpus = _corpus()
        from selros_environments.detic_like import fitted_model

        detector = fitted_model(kind, p.models or None, p.overrides)
        return corpus.corpus_home(int(index), kind, seed=p.seed, resolution=p.resolution, segmenter=p.segmenter,
                                  segmenter_params=p.segmenter_params, detector=detector,
                                  furniture_in_map=p.furniture_in_map, source=p.source, houses=p.houses)
