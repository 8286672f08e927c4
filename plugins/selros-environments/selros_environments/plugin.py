"""Entry point of the selros-environments distribution (imports nothing heavy)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("environment", "home-simulator", "selros_environments.simulator:HomeSimulator",
                   "procedurally generated furnished homes with ground truth, deterministic from a seed"),
        PluginSpec("environment", "procthor", "selros_environments.procthor:ProcthorHouse",
                   "a ProcTHOR house (JSON, or one line of a JSONL / JSONL.gz) read without AI2-THOR"),
        PluginSpec("detector", "visibility", "selros_environments.visibility:VisibilityDetector",
                   "objects of the scene visible from each view (ray casting on the map) with a noise model"),
        PluginSpec("detector", "detic-like", "selros_environments.detic_like:DeticLikeDetector",
                   "LVIS lists like Detic's on the SeLRoS release (own room, neighbours, home-wide, false), "
                   "rates fitted to the dev homes"),
    ]
