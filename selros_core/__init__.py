"""SeLRoS core: plain data types, plugin registry, recipes and the pipeline.

Names are imported on first use, so ``import selros_core`` (and ``selros plugins``)
does not load numpy or pydantic.
"""

from importlib import import_module

from .errors import SelrosError
from .hookspecs import PLUGIN_API_VERSION

__version__ = "0.1.0"

_MODULE_OF = {
    **dict.fromkeys((
        "Command", "Completion", "CompletionRequest", "DatasetReader", "Environment", "Exporter", "LLMBackend",
        "MapReader", "Merger", "Message", "ObjectDetector", "Plugin", "Query", "RoomInterpreter", "Segmenter",
        "SemanticLabeler", "Transcript", "TranscriptEntry"), "interfaces"),
    **dict.fromkeys(("PluginSpec", "Registry", "default_registry", "use_registry"), "registry"),
    **dict.fromkeys((
        "FREE", "OCCUPIED", "ROOM_TYPES", "UNKNOWN", "Boundary", "DetectedObject", "GroundTruth",
        "ImprovedSegmentation", "OccupancyMap", "RoomInfo", "Scene", "SegmentFacts", "Segmentation", "SemanticInfo",
        "View", "Viewpoint", "WorldObject", "room_type_of"), "types"),
}

__all__ = ["PLUGIN_API_VERSION", "SelrosError", "__version__", *_MODULE_OF]


def __getattr__(name: str):
    if name not in _MODULE_OF:
        raise AttributeError(f"module 'selros_core' has no attribute {name!r}")
    value = getattr(import_module(f".{_MODULE_OF[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
