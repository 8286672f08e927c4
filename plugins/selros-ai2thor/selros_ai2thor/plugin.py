"""Entry point of the selros-ai2thor distribution (imports nothing heavy: ai2thor is imported when a scene loads)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("environment", "ai2thor", "selros_ai2thor.environment:AI2ThorEnvironment",
                   "a ProcTHOR house in a running AI2-THOR Unity build: reachable-positions map, top view, "
                   "rendered views"),
        PluginSpec("detector", "ai2thor-metadata", "selros_ai2thor.detector:ThorMetadataDetector",
                   "AI2-THOR's own metadata of the objects each view shows (ground-truth detector)"),
    ]
