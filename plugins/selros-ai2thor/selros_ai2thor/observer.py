"""Views of a running AI2-THOR controller: teleport, grab the RGB frame, keep what the frame showed."""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from selros_core import SelrosError, View

from .geometry import ThorPose, plan_pose
from .metadata import Box, box_from_inclusive


@dataclass
class Observation:
    """What one view showed: the pose used, the RGB frame and the simulator's metadata of that moment."""

    pose: ThorPose
    frame: np.ndarray
    objects: list[dict]
    boxes: dict[str, Box] | None = None
    pixels: dict[str, int] | None = None


@dataclass
class ViewRecord:
    """Bookkeeping of one rendered view: the requested view, the pose used, and whether it came from the cache."""

    view: View
    pose: ThorPose
    cached: bool


@dataclass
class ThorObserver:
    """Renders SeLRoS views with an AI2-THOR controller; a :class:`~selros_core.Scene`'s ``render``.

    Calling it with a :class:`~selros_core.View` returns the (H, W, 3) uint8 RGB
    frame. Each view is planned onto the nearest reachable position
    (:func:`~selros_ai2thor.geometry.plan_pose`); the last ``cache_size``
    observations are kept so that several detectors asking for the same view
    (an image detector and the metadata detector) cost one teleport.

    Parameters
    ----------
    controller
        An ``ai2thor.controller.Controller`` (anything with its ``step(action=..., **args)``).
    reachable : (N, 3) array
        Reachable positions x, y, z.
    horizon : float
        Camera pitch in degrees for every view (positive looks down).
    cache_size : int
        Observations kept.
    """

    controller: Any
    reachable: np.ndarray
    horizon: float = 0.0
    cache_size: int = 8
    history: list[ViewRecord] = field(default_factory=list)
    _cache: OrderedDict = field(default_factory=OrderedDict, repr=False)

    def __call__(self, view: View) -> np.ndarray:
        return self.observe(view).frame

    def observe(self, view: View) -> Observation:
        """Teleport to the view's pose (unless it is cached) and return what the camera saw."""
        pose = plan_pose(view.x, view.y, view.heading, self.reachable, self.horizon)
        key = pose.key()
        if key in self._cache:
            self._cache.move_to_end(key)
            self.history.append(ViewRecord(view, pose, cached=True))
            return self._cache[key]
        event = self.controller.step(action="TeleportFull", **pose.teleport_arguments())
        if not event.metadata.get("lastActionSuccess", False):
            raise SelrosError(
                f"AI2-THOR could not teleport to x={pose.x:.2f} z={pose.z:.2f} yaw={pose.yaw:.0f} for the view at "
                f"map ({view.x:.2f}, {view.y:.2f}) heading {view.heading:.0f}: "
                f"{event.metadata.get('errorMessage') or 'no error message'}")
        observation = observation_from_event(event, pose)
        self._cache[key] = observation
        while len(self._cache) > self.cache_size:
            self._cache.popitem(last=False)
        self.history.append(ViewRecord(view, pose, cached=False))
        return observation

    def close(self) -> None:
        """Stop the controller's Unity process."""
        self.controller.stop()


def observation_from_event(event: Any, pose: ThorPose) -> Observation:
    """Copy what a view needs out of an AI2-THOR event (frame, objects, instance boxes and pixel counts)."""
    frame = np.asarray(event.frame)
    if frame.ndim != 3 or frame.shape[2] != 3:
        raise SelrosError(f"AI2-THOR returned a frame of shape {frame.shape}; expected height x width x 3 RGB "
                          "(is renderImage disabled?)")
    objects = [dict(obj) for obj in event.metadata.get("objects", [])]
    boxes = pixels = None
    if getattr(event, "instance_segmentation_frame", None) is not None:
        masks = event.instance_masks
        boxes, pixels = {}, {}
        for obj in objects:
            object_id = obj["objectId"]
            if object_id not in masks:
                continue
            mask = np.asarray(masks[object_id], dtype=bool)
            count = int(mask.sum())
            if count == 0:
                continue
            rows, cols = np.nonzero(mask)
            boxes[object_id] = box_from_inclusive((int(cols.min()), int(rows.min()), int(cols.max()), int(rows.max())))
            pixels[object_id] = count
    return Observation(pose=pose, frame=frame.astype(np.uint8, copy=True), objects=objects, boxes=boxes, pixels=pixels)
