"""Answer models of the two query levels, their JSON schemas, and a tolerant parser of answer text.

An answer arrives either as JSON (structured output, possibly inside prose or a
code fence) or as lines in the paper's format (``Room 001: Bedroom1``). Parsing
never raises: it returns what it could read and the problems it saw, which the
labeler uses to repair or re-ask.
"""

from __future__ import annotations

import json
import re
from functools import lru_cache
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from selros_core import ROOM_TYPES, room_type_of


class RoomGuess(BaseModel):
    """Room-level answer: the type of one segment."""

    model_config = ConfigDict(extra="ignore")
    room: int = Field(description="the segment id the answer is about")
    room_type: str = Field(description=f"one of {', '.join(ROOM_TYPES)}")
    reason: str = Field("", description="a short justification")


class RoomLabel(BaseModel):
    model_config = ConfigDict(extra="ignore")
    room: int = Field(description="segment id")
    label: str = Field(description="<Type><n>, e.g. Bedroom1; equal labels mean the same real room")
    reason: str = Field("", description="a short justification")


class EnvironmentAnswer(BaseModel):
    """Environment-level (or single-query) answer: one label per segment."""

    model_config = ConfigDict(extra="ignore")
    rooms: list[RoomLabel]


@lru_cache(maxsize=None)
def _schema_text(model: type[BaseModel]) -> str:
    return json.dumps(model.model_json_schema())


def response_schema(model: type[BaseModel]) -> dict[str, Any]:
    """The JSON schema of an answer model (built once per model)."""
    return json.loads(_schema_text(model))


_FENCE = re.compile(r"```(?:json|JSON)?\s*(.*?)```", re.DOTALL)
_ROOM_ID = r"(?:room|segment|space)?[\s_#\-]*0*(\d+)"
_LINE = re.compile(rf"^\W*{_ROOM_ID}\W*?\s*[:=\-–>]+\s*\**\s*([A-Za-z][A-Za-z _\-]*?\s*\d*)\s*\**\s*(?:[(,.;].*)?$",
                   re.IGNORECASE)
_LABEL = re.compile(r"^([A-Za-z][A-Za-z _\-]*?)\s*(\d*)$")


def split_label(label: str) -> tuple[str, int | None]:
    """``'Living room 2'`` -> ('LivingRoom', 2); ``'Bedroom'`` -> ('Bedroom', None)."""
    match = _LABEL.match(label.strip())
    if not match:
        return room_type_of(label), None
    return room_type_of(match.group(1)), int(match.group(2)) if match.group(2) else None


def _json_candidates(text: str) -> list[Any]:
    """Every JSON value that can be read from the text: fenced blocks, the whole text, {...} spans."""
    pieces = [m.group(1) for m in _FENCE.finditer(text)] + [text]
    start = min((i for i in (text.find("{"), text.find("[")) if i >= 0), default=-1)
    if start >= 0:
        end = max(text.rfind("}"), text.rfind("]"))
        if end > start:
            pieces.append(text[start:end + 1])
    values = []
    for piece in pieces:
        piece = piece.strip()
        try:
            values.append(json.loads(piece))
            continue
        except ValueError:
            pass
        try:
            values.append(json.loads(_repair_json(piece)))
        except ValueError:
            continue
    return values


def _repair_json(text: str) -> str:
    """Common slips: trailing commas, single quotes, missing closing brackets."""
    text = re.sub(r",\s*([}\]])", r"\1", text)
    if "'" in text and '"' not in text:
        text = text.replace("'", '"')
    closers = []
    in_string = False
    for ch, prev in zip(text, " " + text):
        if ch == '"' and prev != "\\":
            in_string = not in_string
        elif not in_string and ch in "{[":
            closers.append("}" if ch == "{" else "]")
        elif not in_string and ch in "}]" and closers:
            closers.pop()
    if in_string:
        text += '"'
    return re.sub(r",\s*$", "", text) + "".join(reversed(closers))


def _label_pairs_from_json(value: Any) -> list[tuple[int, str]] | None:
    """(segment id, label) pairs from the shapes a model may use for the environment answer."""
    if isinstance(value, dict) and "rooms" in value:
        value = value["rooms"]
    if isinstance(value, list):
        pairs = []
        for item in value:
            try:
                entry = RoomLabel.model_validate(_coerce_room(item))
            except (ValidationError, TypeError, ValueError):
                continue
            pairs.append((entry.room, entry.label))
        return pairs
    if isinstance(value, dict):
        pairs = []
        for key, label in value.items():
            match = re.fullmatch(_ROOM_ID, str(key).strip(), re.IGNORECASE)
            if match and isinstance(label, str):
                pairs.append((int(match.group(1)), label))
        return pairs
    return None


def _coerce_room(item: Any) -> Any:
    if isinstance(item, dict) and isinstance(item.get("room"), str):
        match = re.search(r"\d+", item["room"])
        item = {**item, "room": int(match.group(0)) if match else item["room"]}
    return item


def _label_pairs_from_lines(text: str) -> list[tuple[int, str]]:
    pairs = []
    for line in text.splitlines():
        match = _LINE.match(line.strip())
        if match:
            pairs.append((int(match.group(1)), match.group(2).strip()))
    return pairs


def parse_environment_answer(text: str) -> list[tuple[int, str]]:
    """Every (segment id, label) pair the answer states, in order, duplicates kept."""
    for value in _json_candidates(text):
        pairs = _label_pairs_from_json(value)
        if pairs:
            return pairs
    return _label_pairs_from_lines(text)


def parse_room_answer(text: str, room: int) -> str | None:
    """The room type a room-level answer gives for segment ``room`` (None when none is readable)."""
    for value in _json_candidates(text):
        if isinstance(value, dict):
            for key in ("room_type", "type", "label"):
                if isinstance(value.get(key), str):
                    return split_label(value[key])[0]
    for seg, label in _label_pairs_from_lines(text):
        if seg == room:
            return split_label(label)[0]
    words = {room_type_of(w): w for w in re.findall(r"[A-Za-z]+(?:\s?room)?", text)}
    found = [t for t in ROOM_TYPES if t in words]
    return found[0] if len(found) == 1 else None
