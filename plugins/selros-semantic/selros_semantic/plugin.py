"""Registration of the semantic stage's plugins (imports nothing heavy)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("labeler", "hierarchical", "selros_semantic.labeler:HierarchicalLabeler",
                   "room-level then environment-level query (paper's hierarchical query) and the "
                   "obj_info / obj_room_info single-query ablations"),
        PluginSpec("backend", "offline", "selros_semantic.offline:OfflineReasoner",
                   "rule-based commonsense reasoner over the structured facts (no network, no model)"),
        PluginSpec("backend", "replay", "selros_semantic.replay:ReplayBackend",
                   "record completions to a cassette file and replay them exactly, offline"),
    ]
