"""The files of a run: semantic.json, label images, overview, transcript, recipe and metrics."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .errors import SelrosError
from .interpret import room_outlines
from .types import room_type_of

if TYPE_CHECKING:
    from .pipeline import RunResult


def semantic_document(result: RunResult) -> dict[str, Any]:
    """The content of semantic.json: one entry per final room, and per input segment."""
    members: dict[int, list[int]] = {}
    for seg, room in sorted(result.improved.mapping.items()):
        members.setdefault(room, []).append(seg)
    outlines = room_outlines(result.improved.labels, result.scene.map)
    rooms = []
    for room, info in sorted(result.improved.rooms.items()):
        label = result.improved.room_labels.get(room, f"Room{room}")
        segs = members.get(room, [])
        rooms.append({
            "id": room, "label": label, "type": room_type_of(label),
            "area_m2": info.area_m2, "area_pct": info.area_pct, "length_m": info.length_m, "width_m": info.width_m,
            "adjacent": info.adjacent,
            "objects": sorted({o for s in segs for o in result.observations[s].objects}),
            "merged_from": segs,
            "viewpoint": result.room_viewpoints[room].model_dump() if room in result.room_viewpoints else None,
            "outline_m": [[list(point) for point in ring] for ring in outlines.get(room, [])],
        })
    segments = [{
        "id": seg, "label": result.semantic.labels.get(seg), "first_guess": result.semantic.first_guess.get(seg),
        "room": result.improved.mapping.get(seg), "objects": result.observations[seg].objects,
        "sightings": result.observations[seg].sightings,
        "seen_elsewhere": {str(holder): labels for holder, labels in result.observations[seg].seen_elsewhere.items()},
        "viewpoint": result.viewpoints[seg].model_dump(), **info.model_dump(exclude={"id"}),
    } for seg, info in sorted(result.segmentation.rooms.items())]
    return {
        "home": result.scene.id, "resolution": result.scene.map.resolution, "origin": list(result.scene.map.origin),
        "rooms": rooms, "segments": segments, "warnings": result.semantic.warnings,
        "skipped": result.scene.skipped, "timings_s": result.timings, "llm_usage": result.transcript.totals(),
    }


def check_writable(out_dir: Path) -> None:
    """Fail before any work if the output directory cannot be created or written."""
    target = out_dir
    while not os.path.lexists(target):
        target = target.parent
    if not target.exists():
        raise SelrosError(f"output directory {out_dir} cannot be created: {target} is a symbolic link that leads "
                          "nowhere (dangling, or a loop)")
    if not target.is_dir():
        raise SelrosError(f"output directory {out_dir} cannot be created: {target} is a file")
    try:
        with tempfile.TemporaryDirectory(dir=target, prefix=".selros-check-"):
            pass
    except OSError as error:
        raise SelrosError(f"output directory {out_dir} is not writable: {error.strerror}") from None


def write_outputs(result: RunResult, out_dir: str | Path) -> Path:
    """Write every output file of a run into ``out_dir``, all or nothing.

    Files are written to a temporary folder beside ``out_dir`` and moved in only once
    all of them are complete.
    """
    out_dir = Path(out_dir)
    check_writable(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=out_dir.parent))
    try:
        _write_files(result, staging)
        out_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "metrics.json").unlink(missing_ok=True)
        for produced in staging.iterdir():
            produced.replace(out_dir / produced.name)
    except OSError as error:  # a full disk, or the folder removed meanwhile
        raise SelrosError(f"could not write the outputs to {out_dir}: {error.strerror or error}") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return out_dir


def _write_files(result: RunResult, staging: Path) -> None:
    """Every output file of a run, into the staging folder."""
    import cv2
    import numpy as np
    import yaml

    from . import mapio
    from .overview import draw_overview

    mapio.save_labels(result.segmentation.labels, staging / "segmentation.png")
    mapio.save_labels(result.improved.labels, staging / "improved.png")
    mapio.write_image(staging / "overview.png", draw_overview(result))
    write_json(staging / "semantic.json", semantic_document(result))
    with open(staging / "transcript.jsonl", "w") as handle:
        for entry in result.transcript.entries:
            handle.write(entry.model_dump_json() + "\n")
    top_view = result.scene.meta.get("top_view")
    if isinstance(top_view, dict) and isinstance(top_view.get("image"), np.ndarray):
        mapio.write_image(staging / "top_view.png", cv2.cvtColor(top_view["image"], cv2.COLOR_RGB2BGR))
    if result.recipe:
        (staging / "recipe.yaml").write_text(yaml.safe_dump(result.recipe, sort_keys=False))
    if result.metrics is not None:
        write_json(staging / "metrics.json", result.metrics)


def write_json(path: Path, data: Any) -> None:
    """Write JSON through a temporary file, so a reader never sees half a file."""
    partial = path.with_name(f".{path.name}.partial")
    try:
        partial.write_text(json.dumps(data, indent=2, default=json_default) + "\n")
        partial.replace(path)
    except OSError:
        partial.unlink(missing_ok=True)
        raise


def json_default(value: Any) -> Any:
    """``json.dumps`` default for the documents SeLRoS writes: numpy scalars and paths."""
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot serialise {type(value).__name__}")
