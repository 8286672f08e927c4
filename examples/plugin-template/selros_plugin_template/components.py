"""Rooms as the parts of the free space that stay apart once the doorways are closed."""

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage

from selros_core import OccupancyMap, Segmenter


class DoorwayComponents(Segmenter):
    """Erode the free space by half a doorway, label what stays apart, grow it back."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        door_width_m: float = Field(1.0, gt=0, description="widest doorway to close, metres")

    def segment(self, occupancy: OccupancyMap) -> np.ndarray:
        free = occupancy.free
        radius = max(1, round(self.params.door_width_m / 2 / occupancy.resolution))
        cores, count = ndimage.label(ndimage.binary_erosion(free, iterations=radius))
        if count == 0:  # nothing is wider than a doorway: the free space is one room per component
            cores, count = ndimage.label(free)
        # every free pixel joins the nearest core
        _, (rows, cols) = ndimage.distance_transform_edt(cores == 0, return_indices=True)
        return np.where(free, cores[rows, cols], 0).astype(np.int32)
