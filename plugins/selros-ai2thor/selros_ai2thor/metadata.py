"""AI2-THOR object metadata -> SeLRoS detections and world objects (pure functions on plain dicts)."""

from __future__ import annotations

from typing import Iterable, Literal, Mapping

from selros_core import DetectedObject, SelrosError, WorldObject

Box = tuple[float, float, float, float]


def detections_from_metadata(objects: Iterable[Mapping], boxes: Mapping[str, Box] | None = None,
                             pixels: Mapping[str, int] | None = None,
                             source: Literal["visible", "in_frame"] = "visible",
                             ignore_types: Iterable[str] = (), min_pixels: int = 0) -> list[DetectedObject]:
    """The simulator's own knowledge of what a frame shows, as ground-truth detections.

    Parameters
    ----------
    objects : iterable of dict
        ``event.metadata["objects"]``: each with ``objectId``, ``objectType`` and ``visible``.
    boxes : mapping objectId -> (x0, y0, x1, y1), optional
        Image boxes of the objects seen in the frame (from the instance segmentation),
        in pixels with exclusive right/bottom edges.
    pixels : mapping objectId -> int, optional
        Number of frame pixels each object covers.
    source : {"visible", "in_frame"}
        ``"visible"``: AI2-THOR's ``visible`` flag (in the field of view and within the
        controller's visibilityDistance). ``"in_frame"``: every object the instance
        segmentation shows in the frame at any distance (needs ``boxes``).
    ignore_types : iterable of str
        Object types never reported (e.g. structural ones such as Floor).
    min_pixels : int
        Objects covering fewer frame pixels are dropped (needs ``pixels`` when > 0).

    Returns
    -------
    list of DetectedObject
        One per object, label = AI2-THOR objectType, score 1.0, box when known,
        position (AI2-THOR x, z = map x, y) when the metadata gives one; in metadata order.
    """
    if source == "in_frame" and boxes is None:
        raise SelrosError("detections from source 'in_frame' need the frame's instance segmentation; "
                          "set render_instance_segmentation: true on the ai2thor environment or use source: visible")
    if min_pixels > 0 and pixels is None:
        raise SelrosError("min_pixels needs the frame's instance segmentation; set render_instance_segmentation: "
                          "true on the ai2thor environment or min_pixels: 0")
    ignored = set(ignore_types)
    detections = []
    for obj in objects:
        object_id, object_type = obj["objectId"], obj["objectType"]
        if object_type in ignored:
            continue
        box = boxes.get(object_id) if boxes is not None else None
        seen = bool(obj.get("visible", False)) if source == "visible" else box is not None
        if not seen:
            continue
        if min_pixels > 0 and pixels.get(object_id, 0) < min_pixels:
            continue
        position = obj.get("position")
        detections.append(DetectedObject(label=object_type, score=1.0,
                                         box=tuple(float(v) for v in box) if box is not None else None,
                                         position=(float(position["x"]), float(position["z"])) if position else None))
    return detections


def world_objects_from_metadata(objects: Iterable[Mapping]) -> list[WorldObject]:
    """Objects of the loaded house as SeLRoS world objects, in map metres.

    Position (x, z) becomes map (x, y); the footprint is the axis-aligned bounding
    box's floor rectangle; pickupable objects are not obstacles.
    """
    world = []
    for obj in objects:
        position = obj["position"]
        box = obj.get("axisAlignedBoundingBox") or {}
        footprint: list[tuple[float, float]] = []
        height = 0.0
        if box.get("center") and box.get("size"):
            cx, cz = float(box["center"]["x"]), float(box["center"]["z"])
            hx, hz = float(box["size"]["x"]) / 2, float(box["size"]["z"]) / 2
            footprint = [(cx - hx, cz - hz), (cx + hx, cz - hz), (cx + hx, cz + hz), (cx - hx, cz + hz)]
            height = float(box["size"]["y"])
        world.append(WorldObject(id=str(obj["objectId"]), type=str(obj["objectType"]), x=float(position["x"]),
                                 y=float(position["z"]), footprint=footprint, height=height,
                                 obstacle=not bool(obj.get("pickupable", False))))
    return world


def box_from_inclusive(box: tuple[int, int, int, int]) -> Box:
    """AI2-THOR's inclusive pixel box (col_min, row_min, col_max, row_max) -> (x0, y0, x1, y1) with exclusive edges."""
    c0, r0, c1, r1 = box
    return (float(c0), float(r0), float(c1 + 1), float(r1 + 1))
