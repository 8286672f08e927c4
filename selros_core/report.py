"""The report of ``selros eval``: mean scores, the Markdown comparison table and the plots."""

from __future__ import annotations

from pathlib import Path
from typing import Any

SUMMARY_METRICS = ("iou", "msiou", "precision", "recall", "input_iou", "input_msiou")


def mean_scores(homes: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """Means over scored homes; semantic accuracy over all judged segments of the dataset.

    ``accuracy`` is total correct / total judged segments (None when no segment
    could be judged), not a mean of per-home shares.
    """
    mean: dict[str, Any] = {}
    for name in SUMMARY_METRICS:
        values = [home[name] for home in homes.values()]
        mean[name] = sum(values) / len(values) if values else None
    for key in ("accuracy", "accuracy_improved"):
        correct = sum(home[f"{key}_counts"][0] for home in homes.values())
        judged = sum(home[f"{key}_counts"][1] for home in homes.values())
        mean[key] = correct / judged if judged else None
        mean[f"{key}_counts"] = [correct, judged]
    for name in ("segments", "rooms", "gt_rooms"):
        values = [home[name] for home in homes.values()]
        mean[name] = sum(values) / len(values) if values else None
    mean["homes"] = len(homes)
    return mean


def _percent(value: float | None) -> str:
    return "–" if value is None else f"{100 * value:.2f}"


TABLE_ROWS = (
    ("IoU", "iou", _percent), ("MSIoU", "msiou", _percent),
    ("semantic accuracy (S)", "accuracy", _percent), ("semantic accuracy (S')", "accuracy_improved", _percent),
    ("precision (Bormann)", "precision", _percent), ("recall (Bormann)", "recall", _percent),
    ("IoU of S (before merge)", "input_iou", _percent), ("MSIoU of S (before merge)", "input_msiou", _percent),
    ("segments per home (S)", "segments", lambda v: "–" if v is None else f"{v:.1f}"),
    ("rooms per home (S')", "rooms", lambda v: "–" if v is None else f"{v:.1f}"),
    ("ground-truth rooms per home", "gt_rooms", lambda v: "–" if v is None else f"{v:.1f}"),
)


SAME_WITHOUT_MERGE = {"input_iou": "iou", "input_msiou": "msiou", "rooms": "segments"}


def markdown_table(methods: dict[str, dict[str, Any]], dataset: str) -> str:
    """The comparison table (methods as columns, like the paper's Tables I and II) and per-home scores.

    Rows no method has a value for, and the before-merge rows when no method merged
    anything, are left out.
    """
    names = list(methods)
    header = "| | " + " | ".join(names) + " |\n|---|" + "---:|" * len(names) + "\n"
    lines = [f"Dataset `{dataset}`; scores in %.\n", header.rstrip("\n")]
    for title, key, show in TABLE_ROWS:
        values = [methods[n]["mean"].get(key) for n in names]
        if all(value is None for value in values):
            continue  # e.g. accuracy when no method labels segments
        if key in SAME_WITHOUT_MERGE and all(methods[n]["mean"][key] == methods[n]["mean"][SAME_WITHOUT_MERGE[key]]
                                             for n in names):
            continue  # no method merged anything: S = S'
        lines.append(f"| {title} | " + " | ".join(show(value) for value in values) + " |")
    lines.append("| homes scored / failed | " + " | ".join(
        f"{len(methods[n]['homes'])} / {len(methods[n]['failed'])}" for n in names) + " |")
    homes = sorted({home for n in names for home in (*methods[n]["homes"], *methods[n]["failed"])})
    lines += ["", "Per home, IoU / MSIoU of S' (%):", "", header.rstrip("\n")]
    for home in homes:
        cells = []
        for n in names:
            entry = methods[n]["homes"].get(home)
            cells.append(f"{_percent(entry['iou'])} / {_percent(entry['msiou'])}" if entry else "failed")
        lines.append(f"| {home} | " + " | ".join(cells) + " |")
    failures = [(n, home, error) for n in names for home, error in methods[n]["failed"].items()]
    if failures:
        lines += ["", "Failed homes:", ""]
        lines += [f"- {n} / {home}: {error}" for n, home, error in failures]
    return "\n".join(lines) + "\n"


def import_plotting() -> None:
    import matplotlib.backends.backend_agg  # noqa: F401  (what Figure.savefig uses for PNG)
    import matplotlib.figure  # noqa: F401


def write_plots(methods: dict[str, dict[str, Any]], out_dir: Path) -> list[Path]:
    """``per_home.png`` (IoU and MSIoU bars per home and method) and ``iou_vs_segments.png``."""
    from matplotlib.figure import Figure

    names = list(methods)
    homes = sorted({home for n in names for home in methods[n]["homes"]})
    if not homes:
        return []
    width = 0.8 / len(names)
    figure = Figure(figsize=(min(16, 3 + 0.35 * len(homes) * len(names)), 6))
    axes = figure.subplots(2, 1, sharex=True)
    for axis, key, title in zip(axes, ("iou", "msiou"), ("IoU", "MSIoU")):
        for index, name in enumerate(names):
            values = [methods[name]["homes"].get(home, {}).get(key, 0.0) for home in homes]
            axis.bar([h + index * width for h in range(len(homes))], values, width, label=name)
        axis.set_ylabel(title)
        axis.set_ylim(0, 1)
    axes[0].legend(fontsize="small", ncol=min(4, len(names)))
    if len(homes) <= 60:
        axes[1].set_xticks([h + 0.4 - width / 2 for h in range(len(homes))], homes, rotation=90, fontsize="small")
    else:
        axes[1].set_xlabel(f"{len(homes)} homes")
        axes[1].set_xticks([])
    figure.tight_layout()
    per_home = out_dir / "per_home.png"
    figure.savefig(per_home, dpi=100)

    figure = Figure(figsize=(6, 4.5))
    axis = figure.subplots()
    for name in names:
        entries = list(methods[name]["homes"].values())
        axis.scatter([e["rooms"] for e in entries], [e["iou"] for e in entries], label=name, alpha=0.7, s=18)
    axis.set_xlabel("segments of the scored segmentation S'")
    axis.set_ylabel("IoU")
    axis.set_ylim(0, 1)
    axis.legend(fontsize="small")
    figure.tight_layout()
    scatter = out_dir / "iou_vs_segments.png"
    figure.savefig(scatter, dpi=100)
    return [per_home, scatter]
