"""SeLRoS geometric room segmenters: morphological, distance, Voronoi and VRF.

The algorithms are plain functions on numpy arrays in the submodules
(``selros_segmenters.morphological.segment_morphological`` and so on); the
``Segmenter`` plugin classes beside them are thin adapters registered through
``selros_segmenters.plugin``. This package module imports nothing heavy so that
listing plugins stays fast.
"""

__version__ = "0.1.0"
