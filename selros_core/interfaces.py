"""The narrow interfaces of the pipeline's stages.

Each plugin is a class with a nested pydantic ``Params`` model (its recipe options)
and a constructor that takes one validated ``Params`` instance. The registry builds
it from the recipe; embedding code can build it directly.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Iterable, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .errors import SelrosError
from .types import (
    DetectedObject,
    OccupancyMap,
    RoomInfo,
    Scene,
    SegmentFacts,
    SemanticInfo,
    View,
)

if TYPE_CHECKING:
    import argparse

    from .pipeline import RunResult


class NoParams(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Plugin:
    """Base of every plugin class: holds its validated parameters."""

    Params: ClassVar[type[BaseModel]] = NoParams

    def __init__(self, params: BaseModel | Mapping[str, Any] | None = None) -> None:
        if not isinstance(params, self.Params):
            from .registry import validated_params

            where = f"{type(self).__name__} params"
            if isinstance(params, BaseModel):  # another plugin's Params: its keys are checked against ours
                params = params.model_dump()
            elif not (params is None or isinstance(params, Mapping)):
                raise SelrosError(f"{where} must be a dict or {type(self).__name__}.Params, got "
                                  f"{type(params).__name__}")
            params = validated_params(self.Params, params, where)
        self.params = params


class Segmenter(Plugin, ABC):
    """Occupancy map -> label image S (int32, 0 = no room, 1..N segments)."""

    @abstractmethod
    def segment(self, occupancy: OccupancyMap) -> np.ndarray: ...


class ObjectDetector(Plugin, ABC):
    """Views of a scene -> the objects detected in each view (one list per view, same order)."""

    @abstractmethod
    def detect(self, scene: Scene, views: list[View]) -> list[list[DetectedObject]]: ...


class RoomInterpreter(Plugin, ABC):
    """Label image -> facts R_s for every segment."""

    @abstractmethod
    def interpret(self, labels: np.ndarray, resolution: float) -> dict[int, RoomInfo]: ...


class Message(BaseModel):
    role: Literal["system", "user", "assistant"]
    content: str


class Query(BaseModel):
    """The structured question behind a prompt, for reasoners that read facts instead of text."""

    level: Literal["room", "environment"]
    mode: str = Field(description="obj_info | obj_room_info | selros")
    segments: list[SegmentFacts]
    guesses: dict[int, str] = Field(default_factory=dict)
    room_types: list[str]


class CompletionRequest(BaseModel):
    messages: list[Message]
    response_schema: dict[str, Any] | None = Field(default=None, description="JSON schema of the expected answer")
    schema_name: str = "answer"
    query: Query | None = None


class Completion(BaseModel):
    text: str
    model: str = ""
    prompt_tokens: int = 0
    completion_tokens: int = 0
    cost_usd: float = 0.0
    latency_s: float = 0.0


class LLMBackend(Plugin, ABC):
    """Answers completion requests: a hosted or local LLM, a replay cassette, or the offline reasoner."""

    supports_schema: bool = False  # may depend on the model, so instances can set it

    @abstractmethod
    def complete(self, request: CompletionRequest) -> Completion: ...

    def complete_many(self, requests: list[CompletionRequest]) -> list[Completion | Exception]:
        """Answer several independent requests; backends with concurrency override this."""
        results: list[Completion | Exception] = []
        for request in requests:
            try:
                results.append(self.complete(request))
            except Exception as error:  # one failed request must not lose the others
                results.append(error)
        return results


class TranscriptEntry(BaseModel):
    stage: str
    attempt: int = 1
    request: CompletionRequest
    completion: Completion | None = None
    error: str | None = None


class Transcript(BaseModel):
    """Every prompt and answer of a run, in order."""

    entries: list[TranscriptEntry] = Field(default_factory=list)

    def add(self, entry: TranscriptEntry) -> None:
        self.entries.append(entry)

    def totals(self) -> dict[str, float]:
        done = [e.completion for e in self.entries if e.completion is not None]
        return {
            "requests": len(self.entries),
            "prompt_tokens": sum(c.prompt_tokens for c in done),
            "completion_tokens": sum(c.completion_tokens for c in done),
            "cost_usd": round(sum(c.cost_usd for c in done), 6),
            "failed_requests": len(self.errors()),
        }

    def errors(self) -> list[str]:
        """The error of every failed request, in order."""
        return [e.error for e in self.entries if e.error is not None]


class SemanticLabeler(Plugin, ABC):
    """Segment facts -> semantic information I, asking an LLMBackend."""

    @abstractmethod
    def label(self, segments: list[SegmentFacts], backend: LLMBackend, transcript: Transcript) -> SemanticInfo: ...


class Merger(Plugin, ABC):
    """(S, I) -> merged label image S' and the old id -> new id mapping."""

    @abstractmethod
    def merge(
        self, labels: np.ndarray, semantic: SemanticInfo, rooms: dict[int, RoomInfo]
    ) -> tuple[np.ndarray, dict[int, int]]: ...


class Environment(Plugin, ABC):
    """Produces one scene (map, ground truth, objects, maybe a renderer) from its parameters."""

    @abstractmethod
    def load(self) -> Scene: ...


class DatasetReader(Plugin, ABC):
    """Lists and loads the homes of a dataset found at a location (a path, or a count for generators)."""

    @abstractmethod
    def home_ids(self, location: str) -> list[str]: ...

    @abstractmethod
    def load(self, location: str, home_id: str) -> Scene: ...

    def scenes(self, location: str) -> Iterable[Scene]:
        for home_id in self.home_ids(location):
            yield self.load(location, home_id)


class MapReader(Plugin, ABC):
    """Reads an occupancy map from a file type the core does not read (a bag, a database).

    Its plugin name says what it reads: a file suffix (``.mcap``), or for a folder the name
    of a file the folder holds (``metadata.yaml``). ``selros segment`` and ``input.map`` use it.
    """

    @abstractmethod
    def read(self, path: Path) -> OccupancyMap: ...


class Exporter(Plugin, ABC):
    """Writes a run's results to one more file; ``selros run --NAME PATH`` uses the exporter named NAME.

    ``export`` must write to a temporary file and move it into place, so a failure leaves nothing half-written.
    """

    def check(self, path: Path) -> None:
        """Raise SelrosError before the run if ``path`` is not a target this exporter can write."""

    @abstractmethod
    def export(self, result: RunResult, path: Path) -> None: ...


class Command(Plugin, ABC):
    """A ``selros NAME`` sub-command provided by a plugin (NAME is its plugin name)."""

    @abstractmethod
    def add_arguments(self, parser: argparse.ArgumentParser) -> None: ...

    @abstractmethod
    def run(self, args: argparse.Namespace) -> None: ...


KINDS: dict[str, type[Plugin]] = {
    "segmenter": Segmenter,
    "detector": ObjectDetector,
    "interpreter": RoomInterpreter,
    "labeler": SemanticLabeler,
    "backend": LLMBackend,
    "merger": Merger,
    "environment": Environment,
    "dataset": DatasetReader,
    "map-reader": MapReader,
    "exporter": Exporter,
    "command": Command,
}
