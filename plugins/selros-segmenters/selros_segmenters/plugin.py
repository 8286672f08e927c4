"""Registration of the segmenters; imports nothing heavy (targets load lazily)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("segmenter", "morphological", "selros_segmenters.morphological:MorphologicalSegmenter",
                   "repeated erosion of free space; separating components within the room-area limits are rooms"),
        PluginSpec("segmenter", "distance", "selros_segmenters.distance:DistanceSegmenter",
                   "distance-transform thresholds (per region) with the most room-sized components, grown back"),
        PluginSpec("segmenter", "voronoi", "selros_segmenters.voronoi:VoronoiSegmenter",
                   "generalized Voronoi graph split at critical points (narrow passages)"),
        PluginSpec("segmenter", "vrf", "selros_segmenters.vrf:VRFSegmenter",
                   "Voronoi random field: learned labelling of Voronoi graph nodes (Friedman et al. 2007)"),
    ]
