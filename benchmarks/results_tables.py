"""Regenerate the tables of docs/results.md with ``selros eval`` (run_eval) on the shared data.

Tables (each between ``<!-- table:NAME -->`` markers in docs/results.md, which
this script rewrites; the prose around them is kept):

* ``selros30-dev``: the SeLRoS release homes 01-10. The authors' VRF input and
  their SeLRoS output scored by our code (``dataset.segmentation=vrf`` /
  ``selros-output`` with no labeler), the Table II ablations and SeLRoS with the
  offline reasoner on the authors' VRF segments and Detic object lists, and our
  four segmenters on the release maps (``dataset.segmentation=none``).
* ``procthor``: the 40 real ProcTHOR houses of ../shared/data/procthor: the four
  segmenters alone, VRF + visibility detector + offline reasoner in the three
  query modes (default parameters), and the shipped ``examples/procthor.yaml``
  (VRF parameters chosen on tiny-train) with its VRF alone.
* ``bormann``: the five floor plans of Bormann et al. (empty and furnished maps):
  the four segmenters (no room types, so no semantic accuracy).

    nice python benchmarks/results_tables.py                 # every table
    nice python benchmarks/results_tables.py --only procthor # one table
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

import yaml

from selros_core.evaluate import run_eval
from selros_core.report import markdown_table

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data"
RESULTS = ROOT / "docs" / "results.md"
SEGMENTERS = (("Morphological", "morphological"), ("Distance", "distance"), ("Voronoi", "voronoi"),
              ("VRF (ours)", "vrf"))
MODES = (("Obj Info", "obj_info"), ("Obj & Room Info", "obj_room_info"), ("SeLRoS", "selros"))


def recipe(name: str, segmenter: str = "vrf", detector: str | None = None, mode: str | None = None) -> dict:
    """A recipe: a segmenter, optionally a detector and the hierarchical labeler in one mode (offline reasoner)."""
    return {
        "name": name,
        "segmenter": {"name": segmenter},
        "detector": {"name": detector} if detector else None,
        "labeler": {"name": "hierarchical", "params": {"mode": mode}} if mode else None,
        "backend": {"name": "offline"},
    }


def evaluate(out: Path, group: str, recipes: dict[str, dict], dataset: str, overrides: list[str],
             workers: int | None) -> dict[str, dict]:
    """Run one ``selros eval`` over several recipes; their method entries by display name."""
    folder = out / group
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for data in recipes.values():
        path = folder / f"{data['name']}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        paths.append(path)
    document = run_eval(paths, dataset, folder / "eval", overrides, workers=workers, progress=True)
    methods = document["methods"] if "methods" in document else {document["recipe"]: document}
    return {display: methods[data["name"]] for display, data in recipes.items()}


def selros30_dev(out: Path, workers: int | None) -> str:
    dataset = f"selros-release:{DATA / 'selros30-dev'}"
    methods = {}
    methods |= evaluate(out, "release-authors-vrf", {
        "VRF (authors' input)": recipe("vrf-authors"),
        **{f"{title} (offline)": recipe(f"vrf-authors-{mode}", mode=mode) for title, mode in MODES},
    }, dataset, ["dataset.segmentation=vrf"], workers)
    methods |= evaluate(out, "release-authors-selros", {"SeLRoS (authors' output)": recipe("selros-authors")},
                        dataset, ["dataset.segmentation=selros-output"], workers)
    methods |= evaluate(out, "release-segmenters", {title: recipe(name, segmenter=name) for title, name in SEGMENTERS},
                        dataset, ["dataset.segmentation=none"], workers)
    order = ["VRF (authors' input)", "SeLRoS (authors' output)", *[t for t, _ in SEGMENTERS],
             *[f"{t} (offline)" for t, _ in MODES]]
    return markdown_table({n: methods[n] for n in order}, "selros-release:../shared/data/selros30-dev")


def procthor(out: Path, workers: int | None) -> str:
    dataset = f"procthor:{DATA / 'procthor'}"
    shipped = yaml.safe_load((ROOT / "examples" / "procthor.yaml").read_text())
    tuned_vrf = recipe("vrf-procthor-params") | {"segmenter": shipped["segmenter"]}
    methods = evaluate(out, "procthor", {
        **{title: recipe(name, segmenter=name) for title, name in SEGMENTERS},
        **{f"VRF + {title} (offline)": recipe(f"vrf-visibility-{mode}", detector="visibility", mode=mode)
           for title, mode in MODES},
        "VRF, examples/procthor.yaml params": tuned_vrf,
        "examples/procthor.yaml (SeLRoS, offline)": shipped,
    }, dataset, [], workers)
    return markdown_table(methods, "procthor:../shared/data/procthor")


def bormann(out: Path, workers: int | None) -> str:
    dataset = f"map-folder:{DATA / 'ipa-maps'}"
    tables = []
    for maps, title in (("plain", "empty maps"), ("furnished", "furnished maps")):
        methods = evaluate(out, f"bormann-{maps}", {t: recipe(name, segmenter=name) for t, name in SEGMENTERS},
                           dataset, [f"dataset.maps={maps}"], workers)
        tables.append(f"**{title.capitalize()}** (`--set dataset.maps={maps}`)\n\n"
                      + markdown_table(methods, "map-folder:../shared/data/ipa-maps"))
    return "\n".join(tables)


TABLES = {"selros30-dev": selros30_dev, "procthor": procthor, "bormann": bormann}


def replace_section(text: str, name: str, body: str) -> str:
    begin, end = f"<!-- table:{name} -->", f"<!-- /table:{name} -->"
    block = f"{begin}\n{body.rstrip()}\n{end}"
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    if pattern.search(text):
        return pattern.sub(lambda _: block, text)
    return text.rstrip() + "\n\n" + block + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", nargs="+", choices=list(TABLES), default=list(TABLES))
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "results", help="evaluation folders")
    parser.add_argument("--workers", type=int, help="parallel homes (default: the number of cores)")
    parser.add_argument("--results", type=Path, default=RESULTS, help="the Markdown file to update")
    args = parser.parse_args()
    text = args.results.read_text() if args.results.exists() else "# Results\n"
    for name in args.only:
        started = time.perf_counter()
        table = TABLES[name](args.out, args.workers)
        seconds = time.perf_counter() - started
        body = (f"Regenerate: `nice python benchmarks/results_tables.py --only {name}` "
                f"({seconds:.0f} s on this 2-core machine, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}).\n\n"
                + table)
        text = replace_section(text, name, body)
        args.results.write_text(text)
        print(f"{name}: table written to {args.results} ({seconds:.0f} s)")


if __name__ == "__main__":
    main()
