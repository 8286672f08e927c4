"""AI2-THOR metadata -> detections and world objects, on recorded-style metadata the tests write."""

import pytest
from selros_core import SelrosError
from selros_ai2thor.metadata import box_from_inclusive, detections_from_metadata, world_objects_from_metadata


def thor_object(object_id, object_type, visible, x=0.0, z=0.0, size=(0.4, 0.8, 0.6), pickupable=False):
    """One entry of event.metadata['objects'] with the fields AI2-THOR reports."""
    return {
        "objectId": object_id, "objectType": object_type, "name": object_id.split("|")[0], "visible": visible,
        "position": {"x": x, "y": 0.4, "z": z}, "rotation": {"x": 0.0, "y": 90.0, "z": 0.0},
        "distance": 1.0, "pickupable": pickupable,
        "axisAlignedBoundingBox": {"center": {"x": x, "y": size[1] / 2, "z": z},
                                   "size": {"x": size[0], "y": size[1], "z": size[2]}, "cornerPoints": []},
    }


OBJECTS = [
    thor_object("Sofa|1|2", "Sofa", visible=True, x=2.5, z=-1.0),
    thor_object("Mug|3|4", "Mug", visible=False, pickupable=True),
    thor_object("Floor|0|0", "Floor", visible=True),
    thor_object("Television|5|6", "Television", visible=True),
]
BOXES = {"Sofa|1|2": (10.0, 20.0, 110.0, 90.0), "Mug|3|4": (200.0, 50.0, 204.0, 56.0),
         "Floor|0|0": (0.0, 150.0, 300.0, 300.0)}
PIXELS = {"Sofa|1|2": 6000, "Mug|3|4": 20, "Floor|0|0": 40000}


def test_visible_source_reports_the_visible_flag_with_boxes_where_known():
    detections = detections_from_metadata(OBJECTS, BOXES, PIXELS, source="visible", ignore_types=["Floor"])
    assert [(d.label, d.box) for d in detections] == [("Sofa", (10.0, 20.0, 110.0, 90.0)), ("Television", None)]
    assert all(d.score == 1.0 for d in detections)
    assert detections[0].position == (2.5, -1.0)  # AI2-THOR x, z are the map's x, y


def test_in_frame_source_reports_what_the_instance_segmentation_shows():
    detections = detections_from_metadata(OBJECTS, BOXES, PIXELS, source="in_frame", ignore_types=["Floor"])
    assert [d.label for d in detections] == ["Sofa", "Mug"]
    bigger = detections_from_metadata(OBJECTS, BOXES, PIXELS, source="in_frame", ignore_types=["Floor"],
                                      min_pixels=100)
    assert [d.label for d in bigger] == ["Sofa"]
    with_floor = detections_from_metadata(OBJECTS, BOXES, PIXELS, source="in_frame")
    assert [d.label for d in with_floor] == ["Sofa", "Mug", "Floor"]


def test_segmentation_dependent_options_need_the_segmentation():
    with pytest.raises(SelrosError, match="render_instance_segmentation"):
        detections_from_metadata(OBJECTS, None, None, source="in_frame")
    with pytest.raises(SelrosError, match="min_pixels needs the frame's instance segmentation; set render_instance_segmentation: true .* or "
                       "min_pixels: 0"):
        detections_from_metadata(OBJECTS, None, None, source="visible", min_pixels=10)
    assert [d.label for d in detections_from_metadata(OBJECTS, None, None, source="visible")] == [
        "Sofa", "Floor", "Television"]


def test_world_objects_use_x_z_as_map_x_y_with_the_bounding_box_footprint():
    world = world_objects_from_metadata([thor_object("Bed|1|1", "Bed", True, x=2.0, z=-1.0, size=(2.0, 0.6, 1.0)),
                                         thor_object("Mug|2|2", "Mug", True, x=0.5, z=0.5, pickupable=True)])
    bed, mug = world
    assert (bed.id, bed.type, bed.x, bed.y, bed.height, bed.obstacle) == ("Bed|1|1", "Bed", 2.0, -1.0, 0.6, True)
    assert bed.footprint == [(1.0, -1.5), (3.0, -1.5), (3.0, -0.5), (1.0, -0.5)]
    assert mug.obstacle is False


def test_inclusive_boxes_get_exclusive_right_and_bottom_edges():
    assert box_from_inclusive((3, 4, 3, 9)) == (3.0, 4.0, 4.0, 10.0)
