"""Prompt texts of the hierarchical query, rendered from versioned template files.

Templates live in ``selros_semantic/prompts/<version>/*.txt`` and use
``string.Template`` placeholders (``${name}``), so JSON examples need no escaping.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from importlib import resources
from string import Template

from selros_core import ROOM_TYPES, SegmentFacts, SelrosError

TEMPLATE_NAMES = (
    "role", "segment_objects", "segment_facts", "segment_with_guess", "room_query", "environment_query",
    "single_query", "answer_room_json", "answer_room_lines", "answer_environment_json",
    "answer_environment_lines", "reask", "reask_room",
)
OPTIONAL_TEMPLATE_NAMES = ("answer_marker",)


def prompt_versions() -> list[str]:
    root = resources.files("selros_semantic") / "prompts"
    return sorted(p.name for p in root.iterdir() if p.is_dir() and re.fullmatch(r"v\d+", p.name))


def room_name(segment_id: int) -> str:
    """How prompts name a segment: ``Room 007``."""
    return f"Room {segment_id:03d}"


class PromptSet:
    """The templates of one prompt version and the functions that fill them."""

    def __init__(self, version: str = "v1") -> None:
        versions = prompt_versions()
        if version not in versions:
            raise SelrosError(f"unknown prompt version {version!r}; available: {', '.join(versions)}")
        folder = resources.files("selros_semantic") / "prompts" / version
        self.version = version
        self.templates: dict[str, Template] = {}
        for name in TEMPLATE_NAMES + OPTIONAL_TEMPLATE_NAMES:
            path = folder / f"{name}.txt"
            if path.is_file():
                self.templates[name] = Template(path.read_text(encoding="utf-8").strip())
            elif name in TEMPLATE_NAMES:
                raise SelrosError(f"prompt version {version!r} lacks the template {name}.txt")

    def fill(self, name: str, **values: object) -> str:
        try:
            return self.templates[name].substitute({k: str(v) for k, v in values.items()})
        except KeyError as error:
            raise SelrosError(f"prompt template {self.version}/{name}.txt uses ${{{error.args[0]}}}, "
                              f"which the labeler does not provide") from None

    def role(self) -> str:
        return self.fill("role", room_types=", ".join(ROOM_TYPES))

    def answer_section(self, text: str) -> str:
        """The part of an answer after its last marker line (``Answer:`` in v2); all of it without one."""
        if "answer_marker" not in self.templates:
            return text
        marker = self.templates["answer_marker"].template.strip().lower()
        lines = text.splitlines()
        starts = [i for i, line in enumerate(lines) if line.strip().strip("*#").strip().lower() == marker]
        return "\n".join(lines[starts[-1] + 1:]) if starts else text

    def segment(self, segment: SegmentFacts, with_room_info: bool, guess: str | None = None,
                show_guess: bool = False, spread: "LabelSpread | None" = None) -> str:
        """One segment's facts; ``spread`` tells how many segments of the home report each label."""
        info = segment.info
        elsewhere = ""
        if segment.seen_elsewhere:
            elsewhere = "; seen from here but standing in other rooms: " + "; ".join(
                f"{room_name(holder)}: {', '.join(sorted(labels))}"
                for holder, labels in sorted(segment.seen_elsewhere.items()))
        objects = (", ".join(segment.objects) if segment.objects else "none") + elsewhere
        annotated = (", ".join(map((spread or LabelSpread.of([])).annotate, segment.objects)) or "none") + elsewhere
        values = dict(room_name=room_name(info.id), objects=objects, annotated_objects=annotated)
        if not with_room_info:
            text = self.fill("segment_objects", **values)
        else:
            text = self.fill("segment_facts", area_m2=f"{info.area_m2:.2f}", area_pct=f"{info.area_pct:.2f}",
                             length_m=f"{info.length_m:.2f}", width_m=f"{info.width_m:.2f}",
                             neighbours=describe_neighbours(segment), borders=describe_neighbours(segment, with_kind=False), **values)
        if show_guess:
            text = self.fill("segment_with_guess", facts=text, guess=guess or "none")
        return text

    def answer_format(self, level: str, structured: bool, schema: dict, segment_ids: list[int]) -> str:
        if structured:
            return self.fill(f"answer_{level}_json", schema=json.dumps(schema, separators=(",", ":")))
        if level == "room":
            return self.fill("answer_room_lines", room_name=room_name(segment_ids[0]))
        examples = "\n".join(f"{room_name(i)}: <Type><n>" for i in segment_ids[:3])
        if len(segment_ids) > 3:
            examples += "\n..."
        return self.fill("answer_environment_lines", example_lines=examples)

    def examples(self, segment_ids: list[int]) -> dict[str, str]:
        a, b = (segment_ids + segment_ids)[:2] if len(segment_ids) < 2 else segment_ids[:2]
        return {"same_example": f"{room_name(a)}: Bedroom1, {room_name(b)}: Bedroom1",
                "different_example": f"{room_name(a)}: Bedroom1, {room_name(b)}: Bedroom2"}


@dataclass(frozen=True)
class LabelSpread:
    """How many segments of one home report each label: a label reported from most of them says little."""

    counts: dict[str, int]
    segments: int

    @classmethod
    def of(cls, segments: list[SegmentFacts]) -> "LabelSpread":
        counts: dict[str, int] = {}
        for segment in segments:
            for label in set(segment.objects):
                counts[label] = counts.get(label, 0) + 1
        return cls(counts, len(segments))

    def widespread(self, label: str) -> bool:
        """Reported from more than half of the segments, and from at least three."""
        count = self.counts.get(label, 0)
        return count >= 3 and 2 * count > self.segments

    def annotate(self, label: str) -> str:
        """``chair (5 of 6 segments)`` for a widespread label, the label alone otherwise."""
        return f"{label} ({self.counts[label]} of {self.segments} segments)" if self.widespread(label) else label


def describe_neighbours(segment: SegmentFacts, with_kind: bool = True) -> str:
    """``Room 003 (wide opening, 2.1 m), Room 005 (narrow passage, 0.8 m)`` or ``none``.

    Without ``with_kind`` only the length of each shared border: ``Room 003 (2.1 m)``.
    """
    kinds = {"opening": "wide opening, ", "passage": "narrow passage, ", "corner": "touching at a corner, "}
    by_neighbour = {b.neighbour: b for b in segment.info.boundaries}
    parts = []
    for neighbour in segment.info.adjacent:
        boundary = by_neighbour.get(neighbour)
        if boundary is None:
            parts.append(room_name(neighbour))
        else:
            kind = kinds[boundary.kind] if with_kind else ""
            parts.append(f"{room_name(neighbour)} ({kind}{boundary.length_m:.1f} m)")
    return ", ".join(parts) if parts else "none"
