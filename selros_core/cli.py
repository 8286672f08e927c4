"""The ``selros`` command: plugins, segment, run, eval, metrics."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from . import __version__
from .errors import SelrosError

EXIT_BAD_INPUT = 2
VERBOSE_FLAGS = ("-v", "--verbose")
EXPORT_PREFIX = "export:"


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="selros", description="Semantic room segmentation of robot maps.")
    _add_global_options(parser)
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    listing = commands.add_parser("plugins", help="list every registered plugin by kind")
    listing.add_argument("--json", action="store_true", help="print JSON instead of a table")
    listing.add_argument("--params", metavar="[KIND/]NAME", help="the parameters of one plugin: types, defaults, "
                                                               "descriptions (KIND/NAME when several kinds use NAME)")

    segment = commands.add_parser("segment", help="segment one map into rooms (16-bit label PNG)")
    segment.add_argument("map", type=Path, help="PNG/PGM image (with --resolution), ROS map_server YAML, or a file "
                                                "a map-reader plugin reads (a bag, with --topic)")
    segment.add_argument("--algorithm", required=True, help="segmenter plugin name (see `selros plugins`)")
    segment.add_argument("--resolution", type=float, help="metres per pixel of an image map (given with a "
                                                          "map_server YAML, it replaces the YAML's resolution)")
    segment.add_argument("--topic", help="topic of a recording (bag) that carries the map (its map reader's default)")
    segment.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                         help="segmenter parameter, e.g. --set min_room_area_m2=2")
    segment.add_argument("--out", required=True, type=Path, help="output label PNG (a colour preview goes beside it)")

    run = commands.add_parser("run", help="run the whole pipeline of a recipe on its input")
    run.add_argument("recipe", type=Path, help="recipe YAML (stages left out take their defaults)")
    run.add_argument("--out", type=Path, help="output directory (default: out/<recipe name>)")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="DOTTED.KEY=VALUE",
                     help="recipe override, read as YAML, e.g. --set segmenter.params.min_room_area_m2=2 or "
                          "--set detector=null")

    evaluate = commands.add_parser("eval", help="run recipes over a dataset and score them")
    evaluate.add_argument("recipes", type=Path, nargs="+", help="one or more recipes (compared side by side)")
    evaluate.add_argument("--dataset", required=True, help="KIND:PATH, e.g. selros-release:DIR, generated:100, "
                                                           "procthor:FILE.jsonl.gz, map-folder:DIR")
    evaluate.add_argument("--out", type=Path, default=Path("out/eval"), help="output directory (default: out/eval)")
    evaluate.add_argument("--set", dest="overrides", action="append", default=[], metavar="DOTTED.KEY=VALUE",
                          help="recipe override, or dataset.KEY=VALUE for the dataset reader (e.g. "
                               "dataset.segmentation=none to run the recipe's segmenter on release maps)")
    evaluate.add_argument("--executor", choices=("process", "ray"), default="process")
    evaluate.add_argument("--workers", type=int, help="parallel homes (default: number of cores; 1 = in-process)")
    evaluate.add_argument("--address", help="Ray cluster address (with --executor ray)")
    evaluate.add_argument("--resume", action="store_true", help="keep homes already finished in --out")

    metrics = commands.add_parser("metrics", help="IoU / MSIoU of one ground truth / prediction pair")
    metrics.add_argument("ground_truth", type=Path, help="label, colour or drawn (Bormann) ground-truth PNG")
    metrics.add_argument("prediction", type=Path, help="label or colour PNG of the segments")
    metrics.add_argument("--gt-min-pixels", type=int, default=300, help="ground-truth colours under this are noise")
    metrics.add_argument("--pred-min-pixels", type=int, default=50, help="predicted colours under this are noise")
    metrics.add_argument("--json", action="store_true", help="print the metrics as JSON")
    for command in (listing, segment, run, evaluate, metrics):
        _add_global_options(command, after_command=True)
    _add_plugin_options(commands, run)
    return parser


def _add_global_options(parser: argparse.ArgumentParser, after_command: bool = False) -> None:
    """``--version`` and ``--verbose``, accepted before the sub-command and after it."""
    unset = {"default": argparse.SUPPRESS} if after_command else {}  # after: only when given, never a reset
    parser.add_argument("--version", action="version", version=f"selros {__version__}")
    parser.add_argument(*VERBOSE_FLAGS, action="store_true", help="log every stage (and tracebacks) to stderr",
                        **unset)


def _add_plugin_options(commands: argparse._SubParsersAction, run: argparse.ArgumentParser) -> None:
    """Plugin sub-commands (parsed by the plugin, loaded only when used) and ``selros run --EXPORTER PATH``."""
    from .registry import default_registry

    registry = default_registry()
    for name in registry.names("command"):
        if name not in commands.choices:  # a core command keeps its name
            commands.add_parser(name, help=registry.spec("command", name).summary, add_help=False)
    for name in registry.names("exporter"):
        if f"--{name}" not in run._option_string_actions:
            run.add_argument(f"--{name}", type=Path, metavar="PATH", dest=f"{EXPORT_PREFIX}{name}",
                             help=registry.spec("exporter", name).summary)


def _plugins(args: argparse.Namespace) -> None:
    from .registry import default_registry

    registry = default_registry()
    if args.params:
        _plugin_params(registry, args.params, args.json)
        return
    report = registry.report()
    if args.json:
        print(json.dumps(report, indent=2))
        return
    listed = [entry for entries in report["plugins"].values() for entry in entries]
    name_width = max([16, *(len(entry["name"]) for entry in listed)])
    distribution_width = max([22, *(len(entry["distribution"]) for entry in listed)])
    for kind, entries in report["plugins"].items():
        print(f"{kind}:")
        for entry in entries:
            print(f"  {entry['name']:<{name_width}} {entry['distribution']:<{distribution_width}} {entry['summary']}")
    for clash in report["clashes"]:
        outcome = f"{clash['winner']} keeps it" if clash["winner"] else "refused"
        print(f"name clash: {clash['kind']} {clash['name']!r}: {outcome} ({clash['rule']}); "
              f"name the others as {', '.join(clash['shadowed'])}")
    for entry in report["broken"]:
        print(f"broken: {entry['entry_point']} ({entry['distribution']}): {entry['error']}")


def _plugin_params(registry, name: str, as_json: bool) -> None:
    from .registry import describe_params

    spec = registry.find(name)
    rows = describe_params(registry.load_class(spec.kind, spec.qualified_name).Params)
    if as_json:
        print(json.dumps({"kind": spec.kind, "name": spec.name, "distribution": spec.distribution,
                          "target": spec.target, "params": rows}, indent=2))
        return
    print(f"{spec.kind} {spec.name} ({spec.distribution}, {spec.target}): {len(rows)} parameter"
          + ("" if len(rows) == 1 else "s"))
    for row in rows:
        default = "required" if row["required"] else f"default {json.dumps(row['default'])}"
        bounds = f", {' and '.join(row['bounds'])}" if row["bounds"] else ""
        print(f"  {row['name']}: {row['type']}, {default}{bounds}")
        if row["description"]:
            print(f"      {row['description']}")


def _segment(args: argparse.Namespace) -> None:
    from . import mapio
    from .checks import check_labels
    from .errors import collect_segmentation_warnings
    from .recipe import apply_overrides
    from .registry import default_registry

    occupancy = mapio.load_map(args.map, args.resolution, {"topic": args.topic} if args.topic else None)
    params = apply_overrides({}, args.overrides)
    segmenter = default_registry().create("segmenter", args.algorithm, params, where="--set")
    _check_output_file(args.out, args.map)
    labels, notes = collect_segmentation_warnings(segmenter.segment, occupancy)
    labels = check_labels(labels, occupancy.shape, f"segmenter {args.algorithm!r}")
    mapio.save_labels(labels, args.out)
    print(f"{int(labels.max(initial=0))} segments -> {args.out}")
    for note in notes:
        print(f"warning: {note}", file=sys.stderr)


def _check_output_file(path: Path, source: Path) -> None:
    if path.suffix.lower() != ".png":
        raise SelrosError(f"--out {path} must be a .png file")
    if path.is_dir():
        raise SelrosError(f"--out {path} is a directory; give the path of a .png file to write")
    written = {path.resolve(), path.with_name(path.stem + "_preview.png").resolve()}
    if source.resolve() in written:
        raise SelrosError(f"--out {path} would overwrite the input map {source}; give another .png path")
    from .outputs import check_writable

    check_writable(path.parent)
    path.parent.mkdir(parents=True, exist_ok=True)


def _run(args: argparse.Namespace) -> None:
    from .inputs import load_scene
    from .outputs import check_writable, write_outputs
    from .pipeline import STAGES, Pipeline
    from .progress import Progress
    from .recipe import load_recipe

    recipe = load_recipe(args.recipe, args.overrides)
    if recipe.input is None:
        raise SelrosError(f"recipe {args.recipe} has no input: section; add input.environment or input.map "
                          "(or use `selros eval --dataset`)")
    out_dir = args.out or Path("out") / recipe.name
    check_writable(out_dir)
    exports = _exporters(args)
    pipeline = Pipeline.from_recipe(recipe)
    scene = load_scene(recipe.input)
    progress = Progress(len(STAGES), label=f"{recipe.name} {scene.id}")
    result = pipeline.run(scene, on_stage=lambda stage: progress.advance(stage))
    write_outputs(result, out_dir)
    for path, exporter in exports:
        exporter.export(result, path)
        print(f"{scene.id}: results -> {path}")
    summary = f"{len(result.segmentation.rooms)} segments -> {len(result.improved.rooms)} rooms"
    if result.metrics:
        accuracy = result.metrics["accuracy"]
        unjudged = ("no labeler named the rooms" if recipe.labeler is None
                    else "no segment lies mostly in a typed ground-truth room")
        summary += (f"; IoU {100 * result.metrics['iou']:.1f} %, MSIoU {100 * result.metrics['msiou']:.1f} %, "
                    + (f"accuracy {100 * accuracy:.1f} %" if accuracy is not None
                       else f"accuracy not judged ({unjudged})"))
    print(f"{scene.id}: {summary} -> {out_dir}")
    for warning in [*result.scene.skipped, *result.semantic.warnings]:
        print(f"warning: {warning}", file=sys.stderr)


def _exporters(args: argparse.Namespace) -> list:
    """The exporters that ``--NAME PATH`` options of ``selros run`` ask for, their targets checked before any work."""
    from .registry import default_registry

    exports = []
    for dest, path in vars(args).items():
        if dest.startswith(EXPORT_PREFIX) and path is not None:
            exporter = default_registry().create("exporter", dest[len(EXPORT_PREFIX):])
            exporter.check(path)
            exports.append((path, exporter))
    return exports


def _plugin_command(name: str, argv: list[str]) -> None:
    from .registry import default_registry

    registry = default_registry()
    command = registry.create("command", name)
    parser = argparse.ArgumentParser(prog=f"selros {name}", description=registry.spec("command", name).summary)
    command.add_arguments(parser)
    command.run(parser.parse_args(argv))


def _eval(args: argparse.Namespace) -> None:
    from .evaluate import run_eval

    run_eval(args.recipes, args.dataset, args.out, args.overrides, executor=args.executor,
             workers=args.workers, address=args.address, resume=args.resume)


def _metrics(args: argparse.Namespace) -> None:
    from .mapio import read_label_image
    from .metrics import segmentation_metrics

    for option, value in (("--gt-min-pixels", args.gt_min_pixels), ("--pred-min-pixels", args.pred_min_pixels)):
        if value < 0:
            raise SelrosError(f"{option} is a number of pixels, at least 0; got {value}")
    gt = read_label_image(args.ground_truth, min_pixels=args.gt_min_pixels)
    pred = read_label_image(args.prediction, min_pixels=args.pred_min_pixels)
    result = segmentation_metrics(gt, pred)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"IoU {100 * result['iou']:.2f}  MSIoU {100 * result['msiou']:.2f}  "
              f"precision {100 * result['precision']:.2f}  recall {100 * result['recall']:.2f}  "
              f"({result['gt_rooms']} rooms, {result['segments']} segments)")


COMMANDS = {"plugins": _plugins, "segment": _segment, "run": _run, "eval": _eval, "metrics": _metrics}


def main(argv: list[str] | None = None) -> int:
    parser = _build_parser()
    args, plugin_argv = parser.parse_known_args(argv)
    if args.command in COMMANDS and plugin_argv:
        parser.error(f"unrecognized arguments: {' '.join(plugin_argv)}")
    if any(arg in VERBOSE_FLAGS for arg in plugin_argv):  # after a plugin command too: the core's option
        args.verbose = True
        plugin_argv = [arg for arg in plugin_argv if arg not in VERBOSE_FLAGS]
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        if args.command in COMMANDS:
            COMMANDS[args.command](args)
        else:
            _plugin_command(args.command, plugin_argv)
    except SelrosError as error:
        print(f"selros: error: {' '.join(str(error).splitlines())}", file=sys.stderr)  # one line, always
        return EXIT_BAD_INPUT
    except BrokenPipeError:
        sys.stderr.close()  # output piped into a reader that stopped early (e.g. head)
        return 0
    except KeyboardInterrupt:
        print("selros: interrupted", file=sys.stderr)
        return 130
    except Exception as error:
        if args.verbose:
            raise
        where = f" in {error.selros_source}" if hasattr(error, "selros_source") else ""
        print(f"selros: internal error{where}: {type(error).__name__}: {error} (run with --verbose for the traceback)",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
