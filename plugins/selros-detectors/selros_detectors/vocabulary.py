"""Detector vocabularies: the labels an open-vocabulary detector is asked for, and their text queries."""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from selros_core import SelrosError

DEFAULT_VOCABULARY = "household.txt"


@dataclass(frozen=True)
class VocabularyEntry:
    """One label reported in detections, and the phrase the detector is queried with."""

    label: str
    phrase: str


def label_phrase(label: str) -> str:
    """Plain words of a label: AI2-THOR CamelCase or LVIS snake_case with a parenthesised sense.

    ``"AlarmClock"`` -> ``"alarm clock"``, ``"TVStand"`` -> ``"tv stand"``,
    ``"speaker_(stereo_equipment)"`` -> ``"speaker (stereo equipment)"``.
    """
    words = re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", " ", label)
    words = words.replace("_", " ")
    return re.sub(r"\s+", " ", words).strip().lower()


def parse_vocabulary(text: str, source: str) -> list[VocabularyEntry]:
    """Read a vocabulary: one label per line, optionally ``label = query phrase``; ``#`` starts a comment.

    Raises
    ------
    SelrosError
        If the vocabulary is empty, or two entries share a label or a phrase.
    """
    entries: list[VocabularyEntry] = []
    labels: dict[str, int] = {}
    phrases: dict[str, int] = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        label, _, phrase = (part.strip() for part in line.partition("="))
        phrase = phrase or label_phrase(label)
        if not label or not phrase:
            raise SelrosError(f"vocabulary {source} line {number}: expected 'label' or 'label = query phrase'")
        for key, seen, what in ((label, labels, "label"), (phrase.lower(), phrases, "query phrase")):
            if key in seen:
                raise SelrosError(f"vocabulary {source} line {number}: {what} {key!r} already on line {seen[key]}")
            seen[key] = number
        entries.append(VocabularyEntry(label=label, phrase=phrase))
    if not entries:
        raise SelrosError(f"vocabulary {source} has no labels; write one label per line")
    return entries


def load_vocabulary(path: str | None = None) -> list[VocabularyEntry]:
    """The vocabulary at ``path``, or the shipped household vocabulary (AI2-THOR types and LVIS household names)."""
    if path is None:
        text = resources.files("selros_detectors").joinpath("vocabularies", DEFAULT_VOCABULARY).read_text()
        return parse_vocabulary(text, f"(shipped) {DEFAULT_VOCABULARY}")
    file = Path(path).expanduser()
    if not file.is_file():
        raise SelrosError(f"vocabulary file {file} does not exist; give a text file with one label per line, "
                          "or leave vocabulary unset for the shipped household vocabulary")
    try:
        text = file.read_text()
    except (OSError, UnicodeDecodeError) as error:
        raise SelrosError(f"vocabulary file {file} cannot be read as text: {error}") from None
    return parse_vocabulary(text, str(file))
