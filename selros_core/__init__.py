"""SeLRoS core: plain data types, plugin registry, recipes and the pipeline."""

from .errors import SelrosError
from .interfaces import (
    Completion,
    CompletionRequest,
    DatasetReader,
    Environment,
    LLMBackend,
    Merger,
    Message,
    ObjectDetector,
    Plugin,
    Query,
    RoomInterpreter,
    Segmenter,
    SemanticLabeler,
    Transcript,
    TranscriptEntry,
)
from .registry import PluginSpec, Registry, default_registry
from .types import (
    FREE,
    OCCUPIED,
    ROOM_TYPES,
    UNKNOWN,
    Boundary,
    DetectedObject,
    GroundTruth,
    ImprovedSegmentation,
    OccupancyMap,
    RoomInfo,
    Scene,
    SegmentFacts,
    Segmentation,
    SemanticInfo,
    View,
    Viewpoint,
    WorldObject,
    room_type_of,
)

__version__ = "0.1.0"
