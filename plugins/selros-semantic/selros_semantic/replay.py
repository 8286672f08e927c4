"""Record completions to a cassette file and replay them exactly, with no network.

Several processes may record into one cassette at once (``selros eval --workers N``, Ray
workers on one machine): every write holds an exclusive lock on ``<cassette>.lock``, merges
the entries already on disk with its own and atomically replaces the file, so no answer
recorded by any of them is lost.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Literal

from pydantic import BaseModel, ConfigDict, Field

from selros_core import Completion, CompletionRequest, LLMBackend, SelrosError
from selros_core.limits import parse_json, read_input_text
from selros_core.registry import default_registry

CASSETTE_FORMAT = 1


def request_key(request: CompletionRequest) -> str:
    """Stable hash of everything that defines a request (messages, schema, structured query)."""
    canonical = json.dumps(request.model_dump(mode="json"), sort_keys=True, ensure_ascii=False,
                           separators=(",", ":"))
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


def describe_request(request: CompletionRequest) -> str:
    level = f"{request.query.level}-level " if request.query else ""
    prompt = request.messages[-1].content if request.messages else ""
    start = " ".join(prompt.split())[:80]
    return f"{level}request {request.schema_name!r} starting {start!r}"


class InnerBackend(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = Field("offline", description="backend plugin to record through")
    params: dict[str, Any] = Field(default_factory=dict, description="that backend's params")


class ReplayBackend(LLMBackend):
    """Records every request/answer of an inner backend to a cassette, or replays a cassette exactly."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        path: str = Field("cassette.json", description="cassette file (JSON)")
        mode: Literal["record", "replay"] = Field("replay", description="record: ask the inner backend and "
                                                  "store its answers; replay: answer only from the cassette")
        inner: InnerBackend = Field(default_factory=InnerBackend, description="backend used in record mode")

    def __init__(self, params: BaseModel | None = None) -> None:
        super().__init__(params)
        self.path = Path(self.params.path)
        self.entries: dict[str, dict[str, Any]] = {}
        self.inner: LLMBackend | None = None
        if self.params.mode == "replay":
            if not self.path.is_file():
                raise SelrosError(f"replay cassette {self.path} does not exist; record it first with "
                                  f"backend replay, mode: record")
            cassette = self._read()
            self.supports_schema = bool(cassette.get("supports_schema", False))
        else:
            self.inner = default_registry().create("backend", self.params.inner.name, self.params.inner.params,
                                                   where="backend.params.inner.params")
            self.supports_schema = bool(getattr(self.inner, "supports_schema", False))
            if self.path.is_file():
                cassette = self._read()
                if bool(cassette.get("supports_schema", False)) != self.supports_schema:
                    raise SelrosError(f"cassette {self.path} was recorded through a backend "
                                      f"{'with' if cassette.get('supports_schema') else 'without'} structured "
                                      f"output; record into a new file")

    def _read(self) -> dict[str, Any]:
        cassette = self._load()
        self.entries = cassette["entries"]
        return cassette

    def _load(self) -> dict[str, Any]:
        cassette = parse_json(read_input_text(self.path, "replay cassette"), f"replay cassette {self.path}")
        if not isinstance(cassette, dict) or cassette.get("format") != CASSETTE_FORMAT \
                or not isinstance(cassette.get("entries"), dict):
            raise SelrosError(f"{self.path} is not a SeLRoS replay cassette (format {CASSETTE_FORMAT})")
        return cassette

    def _write(self) -> None:
        """Merge this recorder's entries into the cassette on disk, under the cassette's lock."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with _locked(self.path.with_name(self.path.name + ".lock")):
            if self.path.is_file():
                self.entries = {**self._load()["entries"], **self.entries}
            data = {"format": CASSETTE_FORMAT, "supports_schema": self.supports_schema,
                    "recorded_through": self.params.inner.name, "entries": self.entries}
            handle, temporary = tempfile.mkstemp(dir=self.path.parent, prefix=self.path.name, suffix=".tmp")
            try:
                with os.fdopen(handle, "w", encoding="utf-8") as stream:
                    json.dump(data, stream, indent=1, ensure_ascii=False)
                os.replace(temporary, self.path)
            except OSError as error:
                Path(temporary).unlink(missing_ok=True)
                raise SelrosError(f"could not write replay cassette {self.path}: {error.strerror or error}") from None

    def _record(self, request: CompletionRequest, completion: Completion) -> None:
        self.entries[request_key(request)] = {"request": describe_request(request),
                                              "completion": completion.model_dump(mode="json")}

    def _replay(self, request: CompletionRequest) -> Completion:
        entry = self.entries.get(request_key(request))
        if entry is None:
            raise SelrosError(f"replay cassette {self.path} has no answer for the {describe_request(request)}; "
                              f"record it with mode: record")
        return Completion.model_validate(entry["completion"])

    def complete(self, request: CompletionRequest) -> Completion:
        if self.inner is None:
            return self._replay(request)
        completion = self.inner.complete(request)
        self._record(request, completion)
        self._write()
        return completion

    def complete_many(self, requests: list[CompletionRequest]) -> list[Completion | Exception]:
        if self.inner is None:
            return super().complete_many(requests)
        results = self.inner.complete_many(requests)
        for request, result in zip(requests, results):
            if isinstance(result, Completion):
                self._record(request, result)
        self._write()
        return results


@contextmanager
def _locked(lock_path: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``lock_path`` (created if missing) while the block runs."""
    import fcntl

    with open(lock_path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
