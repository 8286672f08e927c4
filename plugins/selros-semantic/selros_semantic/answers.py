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
_NON_WORD = re.compile(r"\W*")
_ROOM_WORD = re.compile(r"(?:room|segment|space)", re.IGNORECASE)
_ID_GAP = re.compile(r"[\s_#\-]*")
_DIGITS = re.compile(r"[0-9]+")
_LABEL_WORDS = re.compile(r"[A-Za-z][A-Za-z _\-]*")
_SEPARATORS = frozenset(":=-–>|")
_LABEL_ENDS = frozenset("(,.;|")
MAX_ID_DIGITS = 9
# Answers are untrusted text: every pattern above is a single character class or literal run, so parsing
# a line is linear in its length (no nested or overlapping quantifiers to backtrack through).


def _room_id(text: str, start: int = 0) -> tuple[int, int] | None:
    """(segment id, end) of ``Room 001`` / ``segment_3`` / ``#4`` / ``5`` at ``start``, or None."""
    word = _ROOM_WORD.match(text, start)
    position = _ID_GAP.match(text, word.end() if word else start).end()
    digits = _DIGITS.match(text, position)
    if digits is None or len(digits.group(0)) > MAX_ID_DIGITS:
        return None
    return int(digits.group(0)), digits.end()


def _line_pair(line: str) -> tuple[int, str] | None:
    """(segment id, label) of an answer line such as ``- **Room 003**: Living room 1 (sofa)``, or None."""
    found = _room_id(line, _NON_WORD.match(line).end())
    if found is None:
        return None
    seg, position = found
    gap = _NON_WORD.match(line, position)
    if not _SEPARATORS.intersection(gap.group(0)):
        return None
    words = _LABEL_WORDS.match(line, gap.end())
    if words is None:
        return None
    digits = _DIGITS.match(line, words.end())
    end = digits.end() if digits else words.end()
    rest = line[end:].lstrip(" \t*")
    if rest and rest[0] not in _LABEL_ENDS:
        return None
    return seg, (words.group(0) + (digits.group(0) if digits else "")).strip()


def split_label(label: str) -> tuple[str, int | None]:
    """``'Living room 2'`` -> ('LivingRoom', 2); ``'Bedroom'`` -> ('Bedroom', None)."""
    text = label.strip()
    words = text.rstrip("0123456789")
    number = text[len(words):]
    if not _LABEL_WORDS.fullmatch(words) or len(number) > MAX_ID_DIGITS:
        return room_type_of(label), None
    return room_type_of(words), int(number) if number else None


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
        except (ValueError, RecursionError):
            pass
        try:
            values.append(json.loads(_repair_json(piece)))
        except (ValueError, RecursionError):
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
            key = str(key).strip()
            found = _room_id(key)
            if found and found[1] == len(key) and isinstance(label, str):
                pairs.append((found[0], label))
        return pairs
    return None


def _coerce_room(item: Any) -> Any:
    if isinstance(item, dict) and isinstance(item.get("room"), str):
        match = re.search(r"\d+", item["room"])
        item = {**item, "room": int(match.group(0)) if match else item["room"]}
    return item


def _label_pairs_from_lines(text: str) -> list[tuple[int, str]]:
    return [pair for pair in map(_line_pair, text.splitlines()) if pair is not None]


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
