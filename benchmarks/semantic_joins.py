"""The learned join model (selros_semantic.joins): corpus cross-validation, then the dev release homes held out.

Corpus: the first ``--homes`` homes of the release-like corpus (source mixed, seed
0, 0.05 m/px), split into ``--folds`` folds (kinds dealt evenly). For every fold
the join model is fitted on the other folds' pairs and scored on the fold's pairs
(log-loss, accuracy, AUC; in-sample beside; and, for how the model carries to
homes unlike its training homes, each kind x source of home held out in turn).
Every candidate recipe setting (the reasoner's ``joins`` / ``join_weight`` and
the merger's evidence; ``CANDIDATES``)
is run on every corpus home with the model of the home's fold (fitted without
it); the setting is chosen by cross-validation over the corpus homes (each fold
scored with the setting best on the other folds; the in-sample choice beside).

Dev: the 15 homes of ``../shared/data/selros30-dev`` are held out entirely: the
packaged model (``knowledge/joins.json``, fitted on the corpus only by
``python -m selros_semantic.fit_joins``) with the setting chosen on the whole
corpus. Their figures choose nothing; all candidates are printed beside.

    nice .venv/bin/python benchmarks/semantic_joins.py [--homes 600] [--folds 5] [--data DIR]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from selros_core.metrics import segmentation_metrics
from selros_environments.corpus import home_source
from selros_core.registry import default_registry
from selros_semantic.crossval import cross_validate, stratified_folds
from selros_semantic.fit_joins import (PACKAGED_PATH, corpus_homes, fit_models, model_file, pair_scores,
                                      recipe_backend, training_rows)
from selros_semantic.joins import FEATURES, load_join_model

sys.path.insert(0, str(Path(__file__).resolve().parent))
from semantic_release import (DEFAULT_DATA, HOUSES, RECIPE, label_home, objective, oracle_merge, pct,  # noqa: E402
                              release_homes, run_home, signed, summarise)

RULE = {"evidence": True, "fragment_m2": 1.0, "wide_border_share": 1.0, "first_guesses": False}
# name -> (backend params laid over the recipe's, merger params)
MERGERS = {"paper merge": {"evidence": False}, "rule merge": RULE,
           **{f"model merge p{p:g}": {"evidence": "model", "join_probability": p} for p in (0.5, 0.7)}}
CANDIDATES: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    **{f"border, {name}": ({"joins": "border"}, merger) for name, merger in MERGERS.items()},
    **{f"model x{w:g}, {name}": ({"joins": "model", "join_weight": w}, merger)
       for w in (1.0, 2.0, 4.0, 8.0) for name, merger in MERGERS.items()},
}


def run_candidates(homes, recipe_backend_params: dict, labeler, model_of: dict[str, str],
                   candidates: dict[str, tuple[dict, dict]] = CANDIDATES) -> dict[str, dict]:
    """Scores of every candidate on every home; ``model_of[home]``: the join model file it is scored with."""
    registry = default_registry()
    table: dict[str, dict] = {name: {} for name in candidates}
    labelled: dict[tuple[str, str], dict] = {}
    mergers: dict[tuple[str, str], Any] = {}
    for name, (backend_params, merger_params) in candidates.items():
        for home in homes:
            params = recipe_backend_params | backend_params
            if params["joins"] == "model":
                params["join_model"] = model_of[home.id]
            key = (json.dumps(params, sort_keys=True), home.id)
            if key not in labelled:
                backend = registry.create("backend", "offline", params)
                labelled[key] = label_home(home, labeler, backend)
            merger_key = (json.dumps(merger_params, sort_keys=True), model_of[home.id])
            if merger_key not in mergers:
                weights = merger_weights(model_of[home.id]) if merger_params["evidence"] == "model" else {}
                mergers[merger_key] = registry.create("merger", "adjacency", merger_params | (
                    {"join_weights": weights} if weights else {}))
            table[name][home.id] = run_home(home, mergers[merger_key], labelled[key])
    return table


def merger_weights(path: str) -> dict[str, float]:
    """The merger's join weights written beside a join model ("": the packaged model's)."""
    return json.loads((Path(path) if path else PACKAGED_PATH).read_text(encoding="utf-8"))["merger_join_weights"]


def home_domain(home_id: str) -> str:
    """Kind and source of a home of the mixed corpus."""
    kind, index = home_id.split("-")
    return f"{kind} {home_source('mixed', int(index))}"


def base_rows(homes) -> dict[str, dict]:
    return {h.id: {"input": segmentation_metrics(h.gt.labels, h.labels),
                   "oracle": segmentation_metrics(h.gt.labels, oracle_merge(h.labels, h.gt.labels))} for h in homes}


def line(name: str, s: dict) -> str:
    if "acc_s" not in s:
        return f"| {name} | {pct(s['iou'])} | {pct(s['msiou'])} | — | — | — |"
    return (f"| {name} | {pct(s['iou'])} | {pct(s['msiou'])} | {pct(s['acc_s'])} | {pct(max(s['worst_drop'], 0))} "
            f"| {len(s['worse_homes'])} |")


HEADER = ["| method | IoU | MSIoU | accuracy of S labels | largest IoU drop below S | homes below S |",
          "|---|---:|---:|---:|---:|---:|"]


def corpus_part(count: int, k: int, pipeline, backend, labeler, recipe_backend_params: dict,
                workdir: Path) -> tuple[list[str], str]:
    homes = corpus_homes(count, str(HOUSES), pipeline)
    ids = [h.id for h in homes]
    folds = stratified_folds({h.id: h.id.split("-")[0] for h in homes}, k)
    x, y, index = training_rows(homes, backend)
    fold_of = {h: f for f, fold in enumerate(folds) for h in fold}
    home_fold = np.array([fold_of[h.id] for h in homes])[index.astype(int)]
    out = [f"Corpus: release-like:{count} (source mixed, seed 0, 0.05 m/px; {len(y)} neighbouring pairs, "
           f"{pct(y.mean())} % one room), {k} folds of homes.", "",
           "| join model | log-loss | accuracy | AUC |", "|---|---:|---:|---:|"]
    model_of, held, inside = {}, [], []
    for f in range(k):
        train = home_fold != f
        model, geometry = fit_models(x[train], y[train])
        path = workdir / f"fold{f}.json"
        path.write_text(model_file(model, geometry), encoding="utf-8")
        model_of.update({h: str(path) for h in folds[f]})
        held.append(pair_scores(model, x[~train], y[~train]))
        inside.append(pair_scores(model, x[train], y[train]))
    domain = np.array([home_domain(h.id) for h in homes])[index.astype(int)]
    unseen = []
    for name in sorted(set(domain)):
        model, _ = fit_models(x[domain != name], y[domain != name])
        unseen.append(pair_scores(model, x[domain == name], y[domain == name]))
    for name, scores in (("held-out folds (cross-validated, the result)", held), ("training folds (in-sample)", inside),
                         ("each kind x source held out in turn (" + ", ".join(sorted(set(domain))) + ")", unseen)):
        out.append(f"| {name} | {np.mean([s['log_loss'] for s in scores]):.3f} "
                   f"| {pct(np.mean([s['accuracy'] for s in scores]))} % | {np.mean([s['auc'] for s in scores]):.3f} |")
    full, full_geometry = fit_models(x, y)
    everything = workdir / "all.json"
    everything.write_text(model_file(full, full_geometry), encoding="utf-8")
    out += ["", "Weights of the model fitted on all these homes (standardised features): "
            + ", ".join(f"{n} {w:+.2f}" for n, w in zip(FEATURES, full.weights)) + ".", ""]
    rows = base_rows(homes)
    table = run_candidates(homes, recipe_backend_params, labeler, model_of)
    names = list(CANDIDATES)
    cv = cross_validate(ids, len(names), lambda c, h: objective(table[names[c]][h], rows[h]["input"]), folds)
    for home_id in ids:
        rows[home_id]["cv"] = table[names[cv.chosen[home_id]]][home_id]
        for name in names:
            rows[home_id][name] = table[name][home_id]
    pick = names[cv.in_sample]
    in_sample = run_candidates(homes, recipe_backend_params, labeler, {h: str(everything) for h in ids},
                               {pick: CANDIDATES[pick]})[pick]
    for home_id in ids:
        rows[home_id]["in_sample"] = in_sample[home_id]
    summary = summarise(rows, ids)
    picks = sorted({names[c] for c in cv.chosen.values()})
    out += ["Corpus homes, each scored with the join model of its fold (fitted without it):", "", *HEADER,
            line("S (our vrf)", summary["input"]),
            line(f"**setting chosen on the other folds (the result; chosen: {'; '.join(picks)})**", summary["cv"]),
            line(f"in-sample: {pick} (the setting best on all these homes) with the model fitted on all of them",
                 summary["in_sample"]),
            *[line(name, summary[name]) for name in names],
            line("oracle merge of S", summary["oracle"]), ""]
    return names[cv.in_sample], "\n".join(out)


def dev_part(data: Path, pipeline, labeler, recipe_backend_params: dict, chosen: str) -> str:
    homes = release_homes(data, pipeline)
    rows = base_rows(homes)
    packaged = load_join_model()
    table = run_candidates(homes, recipe_backend_params, labeler, {h.id: "" for h in homes})
    for home in homes:
        rows[home.id]["recipe"] = run_home(home, pipeline.merger, label_home(home, labeler, pipeline.backend))
        for name in CANDIDATES:
            rows[home.id][name] = table[name][home.id]
    ids = sorted(rows)
    summary = summarise(rows, ids)
    x, y, _ = training_rows(homes, pipeline.backend)
    pairs = pair_scores(packaged, x, y)
    out = [f"Dev release homes ({len(ids)} of `{data.name}`, held out: nothing was chosen on them), the packaged "
           f"join model ({packaged.trained_on}). Its pairs there: {pairs['pairs']} ({pct(pairs['one_room_share'])} % "
           f"one room), log-loss {pairs['log_loss']:.3f}, accuracy {pct(pairs['accuracy'])} %, AUC {pairs['auc']:.3f}.",
           "", *HEADER,
           line("S, the authors' VRF", summary["input"]),
           line("`examples/selros_release.yaml` as it is", summary["recipe"]),
           line(f"**{chosen} (chosen on the corpus: the result)**", summary[chosen]),
           *[line(name, summary[name]) for name in CANDIDATES if name != chosen],
           line("oracle merge of S", summary["oracle"]), "",
           "Per home: IoU of S, change of IoU from S to S' (the recipe as it is; the setting chosen on the corpus), "
           "MSIoU change, oracle:", "",
           "| home | S IoU / MSIoU | ΔIoU recipe | ΔIoU chosen | ΔMSIoU chosen | oracle IoU |",
           "|---|---:|---:|---:|---:|---:|"]
    for home_id in ids:
        row = rows[home_id]
        base = row["input"]
        out.append(f"| {home_id} | {pct(base['iou'])} / {pct(base['msiou'])} "
                   f"| {signed(row['recipe']['iou'] - base['iou'])} "
                   f"| {signed(row[chosen]['iou'] - base['iou'])} | {signed(row[chosen]['msiou'] - base['msiou'])} "
                   f"| {pct(row['oracle']['iou'])} |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--homes", type=int, default=600, help="corpus homes (default: %(default)s)")
    parser.add_argument("--folds", type=int, default=5, help="folds of corpus homes (default: %(default)s)")
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA, help="dev release directory (default: %(default)s)")
    parser.add_argument("--recipe", type=Path, default=RECIPE, help="recipe laid under every candidate")
    args = parser.parse_args(argv)
    pipeline, backend = recipe_backend(str(args.recipe))
    recipe_params = dict(pipeline.recipe.backend.params or {})
    with tempfile.TemporaryDirectory() as workdir:
        chosen, text = corpus_part(args.homes, args.folds, pipeline, backend, pipeline.labeler, recipe_params,
                                   Path(workdir))
        print(text, flush=True)
    if args.data.is_dir():
        print(dev_part(args.data, pipeline, pipeline.labeler, recipe_params, chosen))
    else:
        print(f"(no dev release at {args.data}: dev part skipped)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
