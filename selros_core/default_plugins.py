"""The core's own plugins, registered through the same entry point as third-party ones."""

from .hookspecs import hookimpl
from .registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("interpreter", "room-info", "selros_core.interpret:RoomInfoInterpreter",
                   "area, min-area rectangle, adjacency and boundary kinds (paper's R_s)"),
        PluginSpec("merger", "adjacency", "selros_core.merge:AdjacencyMerger",
                   "union of same-label neighbours whose border, size or first guesses show they are one room "
                   "(evidence: false = the paper's merge)"),
    ]
