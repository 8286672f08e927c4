"""The controller-facing code against a test double of the external ai2thor Controller API.

``FakeController`` stands in for ``ai2thor.controller.Controller`` only: it answers
the actions our code sends (GetReachablePositions, TeleportFull,
GetMapViewCameraProperties, AddThirdPartyCamera) the way AI2-THOR documents them,
with Unity's conventions stated independently of our code (yaw clockwise from +z,
image right = the agent's right). Everything under test is SeLRoS code.
"""

import math

import cv2
import numpy as np
import pytest
from selros_environments.procthor import house_to_scene
from selros_core import FREE, Registry, SelrosError, View
from selros_ai2thor.detector import ThorMetadataDetector
from selros_ai2thor.environment import (
    AI2ThorEnvironment,
    controller_arguments,
    read_house,
    scene_from_controller,
)
from selros_ai2thor.observer import ThorObserver

WIDTH, HEIGHT, FOV = 64, 48, 90.0
AGENT_Y = 0.9


class FakeEvent:
    def __init__(self, metadata, frame=None, masks=None, segmentation=None, third_party=None):
        self.metadata = metadata
        self.frame = frame
        self.instance_masks = masks if masks is not None else {}
        self.instance_segmentation_frame = segmentation
        self.third_party_camera_frames = third_party or []


class FakeController:
    """A 3 m x 2 m room (x in [0, 3], z in [0, 2]) with one object beyond each of its walls' directions."""

    def __init__(self, objects, segmentation=True, refuse=None, reachable_xz=None):
        grid = 0.25
        if reachable_xz is None:
            reachable_xz = [(x, z) for x in np.arange(0.0, 3.0 + 1e-9, grid) for z in np.arange(0.0, 2.0 + 1e-9, grid)]
        self.reachable = [{"x": float(x), "y": AGENT_Y, "z": float(z)} for x, z in reachable_xz]
        self.objects = objects
        self.segmentation = segmentation
        self.refuse = refuse or set()
        self.calls = []
        self.stopped = False
        self.last_event = FakeEvent(self._metadata(True))

    def _metadata(self, success, action_return=None, error="", visible=()):
        objects = [dict(obj, visible=obj["objectId"] in visible) for obj in self.objects]
        return {"lastActionSuccess": success, "errorMessage": error, "actionReturn": action_return,
                "objects": objects}

    def step(self, action, **arguments):
        self.calls.append((action, arguments))
        if action == "GetReachablePositions":
            event = FakeEvent(self._metadata(True, [dict(p) for p in self.reachable]))
        elif action == "TeleportFull":
            event = self._teleport(**arguments)
        elif action == "GetMapViewCameraProperties":
            event = FakeEvent(self._metadata(True, {
                "position": {"x": 1.5, "y": 6.0, "z": 1.0}, "rotation": {"x": 90.0, "y": 0.0, "z": 0.0},
                "orthographic": True, "orthographicSize": 1.5}))
        elif action == "AddThirdPartyCamera":
            top = np.full((40, 60, 3), 255, np.uint8)
            top[0, 0] = (255, 0, 0)  # RGB red in the top-left corner
            event = FakeEvent(self._metadata(True), third_party=[top])
        else:
            event = FakeEvent(self._metadata(False, error=f"unknown action {action}"))
        self.last_event = event
        return event

    def _teleport(self, position, rotation, horizon, standing):
        key = (position["x"], position["z"])
        on_grid = any(abs(p["x"] - key[0]) < 1e-6 and abs(p["z"] - key[1]) < 1e-6 for p in self.reachable)
        if not on_grid or key in self.refuse or position["y"] != AGENT_Y:
            return FakeEvent(self._metadata(False, error=f"position {key} is not reachable"))
        yaw = math.radians(rotation["y"])
        forward = np.array([math.sin(yaw), math.cos(yaw)])   # Unity: yaw 0 faces +z, 90 faces +x
        right = np.array([math.cos(yaw), -math.sin(yaw)])    # the agent's right hand, seen from above
        frame = np.zeros((HEIGHT, WIDTH, 3), np.uint8)
        frame[..., 0] = int(round(rotation["y"])) // 90 * 60  # the frame tells which way it faced
        masks, visible = {}, set()
        for obj in self.objects:
            offset = np.array([obj["position"]["x"] - key[0], obj["position"]["z"] - key[1]])
            ahead, aside = offset @ forward, offset @ right
            if ahead <= 0 or abs(math.degrees(math.atan2(aside, ahead))) >= FOV / 2:
                continue
            col = int(WIDTH / 2 + aside / ahead / math.tan(math.radians(FOV / 2)) * WIDTH / 2)
            mask = np.zeros((HEIGHT, WIDTH), bool)
            mask[HEIGHT // 2 - 3:HEIGHT // 2 + 3, max(col - 3, 0):min(col + 3, WIDTH)] = True
            masks[obj["objectId"]] = mask
            frame[mask] = 255
            if np.linalg.norm(offset) <= 2.0:
                visible.add(obj["objectId"])
        return FakeEvent(self._metadata(True, visible=visible), frame=frame,
                         masks=masks if self.segmentation else {},
                         segmentation=np.zeros((HEIGHT, WIDTH, 3), np.uint8) if self.segmentation else None)

    def stop(self):
        self.stopped = True


def thor_object(object_id, object_type, x, z):
    return {"objectId": object_id, "objectType": object_type, "position": {"x": x, "y": 0.5, "z": z},
            "axisAlignedBoundingBox": {"center": {"x": x, "y": 0.5, "z": z},
                                       "size": {"x": 0.5, "y": 1.0, "z": 0.5}}, "pickupable": False}


# Seen from the room's centre (1.5, 1.0): the sofa towards +x (slightly towards -z, the agent's right
# when facing +x), the bed towards +z, the toilet towards -x and the fridge towards -z.
OBJECTS = [thor_object("Sofa|1", "Sofa", 2.9, 0.7), thor_object("Bed|1", "Bed", 1.5, 2.6),
           thor_object("Toilet|1", "Toilet", 0.1, 1.0), thor_object("Fridge|1", "Fridge", 1.5, -0.6)]


def params(**overrides):
    return AI2ThorEnvironment.Params(**({"scene_name": "FloorPlan1"} | overrides))


def test_scene_map_is_the_reachable_grid_and_world_objects_come_from_metadata():
    controller = FakeController(OBJECTS)
    scene = scene_from_controller(controller, params(top_view=False), house=None, scene_id="FloorPlan1")
    assert scene.id == "FloorPlan1"
    assert scene.map.resolution == 0.05
    assert scene.map.free.sum() == len(controller.reachable) * 25
    for p in controller.reachable:
        assert scene.map.cells[scene.map.world_to_pixel(p["x"], p["z"])] == FREE
    assert [(o.type, o.x, o.y) for o in scene.world_objects] == [("Sofa", 2.9, 0.7), ("Bed", 1.5, 2.6),
                                                                 ("Toilet", 0.1, 1.0), ("Fridge", 1.5, -0.6)]
    assert scene.ground_truth is None
    assert any("no room ground truth" in note for note in scene.skipped)
    assert isinstance(scene.render, ThorObserver)


def test_each_heading_teleports_with_the_matching_yaw_and_sees_what_lies_that_way():
    controller = FakeController(OBJECTS)
    scene = scene_from_controller(controller, params(top_view=False), house=None, scene_id="FloorPlan1")
    views = [View(x=1.5, y=1.0, heading=h) for h in (0.0, 90.0, 180.0, 270.0)]
    detections = ThorMetadataDetector(ThorMetadataDetector.Params(min_pixels=0)).detect(scene, views)
    assert [[d.label for d in per_view] for per_view in detections] == [["Sofa"], ["Bed"], ["Toilet"], ["Fridge"]]
    teleports = [arguments for action, arguments in controller.calls if action == "TeleportFull"]
    assert [t["rotation"]["y"] for t in teleports] == [90.0, 0.0, 270.0, 180.0]
    assert all(t["position"] == {"x": 1.5, "y": AGENT_Y, "z": 1.0} for t in teleports)
    # the sofa lies to the agent's right when it faces +x: right half of the image, not mirrored
    (sofa,) = detections[0]
    assert sofa.box[0] > WIDTH / 2
    frames = [scene.render(view) for view in views]
    assert [int(frame[0, 0, 0]) for frame in frames] == [60, 0, 180, 120]
    assert all(frame.shape == (HEIGHT, WIDTH, 3) and frame.dtype == np.uint8 for frame in frames)


def test_views_are_snapped_to_reachable_positions_and_cached():
    controller = FakeController(OBJECTS)
    scene = scene_from_controller(controller, params(top_view=False), house=None, scene_id="FloorPlan1")
    observer = scene.render
    view = View(x=1.41, y=0.93, heading=0.0)   # between grid points: nearest is (1.5, 1.0)
    first = observer.observe(view)
    second = observer.observe(View(x=1.45, y=1.02, heading=0.0))
    assert second is first
    assert [action for action, _ in controller.calls].count("TeleportFull") == 1
    assert [(record.cached, record.pose.x, record.pose.z) for record in observer.history] == [
        (False, 1.5, 1.0), (True, 1.5, 1.0)]
    assert first.pose.offset_m == pytest.approx(math.hypot(0.09, 0.07))


def test_the_observation_cache_is_bounded():
    controller = FakeController(OBJECTS)
    observer = ThorObserver(controller, np.array([[p["x"], p["y"], p["z"]] for p in controller.reachable]),
                            cache_size=2)
    for heading in (0.0, 90.0, 180.0, 0.0):
        observer.observe(View(x=1.5, y=1.0, heading=heading))
    # heading 0 was evicted by 90 and 180, so it is rendered again
    assert [action for action, _ in controller.calls].count("TeleportFull") == 4


def test_closing_the_observer_stops_the_simulator():
    controller = FakeController(OBJECTS)
    scene = scene_from_controller(controller, params(top_view=False), house=None, scene_id="FloorPlan1")
    scene.render.close()
    assert controller.stopped


def test_a_refused_teleport_is_one_clear_error():
    controller = FakeController(OBJECTS, refuse={(1.5, 1.0)})
    scene = scene_from_controller(controller, params(top_view=False), house=None, scene_id="FloorPlan1")
    with pytest.raises(SelrosError, match=r"could not teleport to x=1.50 z=1.00 yaw=90.*not reachable"):
        scene.render(View(x=1.5, y=1.0, heading=0.0))


def test_visible_source_and_missing_segmentation():
    controller = FakeController(OBJECTS, segmentation=False)
    scene = scene_from_controller(controller, params(top_view=False, render_instance_segmentation=False), None,
                                  "FloorPlan1")
    view = [View(x=0.5, y=1.0, heading=0.0)]
    # from x = 0.5 the sofa is 2.4 m away: in the frame, but beyond the fake's 2 m visibility distance
    visible = ThorMetadataDetector(ThorMetadataDetector.Params(source="visible", min_pixels=0)).detect(scene, view)
    assert visible == [[]]
    nearer = ThorMetadataDetector(ThorMetadataDetector.Params(source="visible", min_pixels=0)).detect(
        scene, [View(x=1.5, y=1.0, heading=0.0)])
    assert [d.label for d in nearer[0]] == ["Sofa"] and nearer[0][0].box is None
    with pytest.raises(SelrosError, match="render_instance_segmentation"):
        ThorMetadataDetector(ThorMetadataDetector.Params()).detect(scene, view)


def test_metadata_detector_refuses_scenes_of_other_environments():
    controller = FakeController(OBJECTS)
    scene = scene_from_controller(controller, params(top_view=False), None, "FloorPlan1")
    scene.render = lambda view: np.zeros((4, 4, 3), np.uint8)
    with pytest.raises(SelrosError, match="works only on scenes of the ai2thor environment"):
        ThorMetadataDetector(ThorMetadataDetector.Params()).detect(scene, [View(x=0, y=0, heading=0)])


def test_top_view_is_georeferenced_and_written_with_the_outputs(tmp_path):
    from selros_core.outputs import write_outputs
    from selros_core.pipeline import Pipeline
    from selros_core.interpret import RoomInfoInterpreter
    from selros_core.merge import AdjacencyMerger

    controller = FakeController(OBJECTS)
    scene = scene_from_controller(controller, params(), None, "FloorPlan1")
    top = scene.meta["top_view"]
    assert top["image"].shape == (40, 60, 3)
    assert top["extent"] == (1.5 - 2.25, 1.5 + 2.25, 1.0 - 1.5, 1.0 + 1.5)
    added = [arguments for action, arguments in controller.calls if action == "AddThirdPartyCamera"]
    assert added[0]["orthographic"] is True and added[0]["rotation"] == {"x": 90.0, "y": 0.0, "z": 0.0}
    scene.segmentation = scene.map.free.astype(np.int32)
    result = Pipeline(segmenter=None, interpreter=RoomInfoInterpreter(), merger=AdjacencyMerger()).run(scene)
    write_outputs(result, tmp_path / "run")
    written = cv2.imread(str(tmp_path / "run" / "top_view.png"))
    assert written.shape == (40, 60, 3) and tuple(written[0, 0]) == (0, 0, 255)  # BGR on disk


def test_controller_arguments_demand_a_build_unless_a_download_is_allowed(tmp_path):
    with pytest.raises(SelrosError, match="needs a Unity build: set local_executable_path"):
        controller_arguments(params(), None)
    with pytest.raises(SelrosError, match="is not a file"):
        controller_arguments(params(local_executable_path=str(tmp_path / "thor-Linux64")), None)
    executable = tmp_path / "thor-Linux64"
    executable.write_text("")
    arguments = controller_arguments(params(local_executable_path=str(executable), platform="CloudRendering",
                                            width=320, height=240, grid_size=0.1, gpu_device=1), None)
    import ai2thor.platform

    assert arguments["local_executable_path"] == str(executable)
    assert arguments["platform"] is ai2thor.platform.CloudRendering
    assert (arguments["width"], arguments["height"], arguments["gridSize"]) == (320, 240, 0.1)
    assert arguments["scene"] == "FloorPlan1" and arguments["gpu_device"] == 1
    house = {"rooms": []}
    downloaded = controller_arguments(params(scene_name=None, house="h.json", allow_download=True,
                                             commit_id="abc123"), house)
    assert downloaded["scene"] is house and downloaded["commit_id"] == "abc123"
    assert "local_executable_path" not in downloaded


def test_load_without_a_build_fails_before_starting_anything():
    registry = Registry()
    environment = registry.create("environment", "ai2thor", {"scene_name": "FloorPlan1"})
    with pytest.raises(SelrosError, match="needs a Unity build"):
        environment.load()


def test_params_need_exactly_one_source():
    registry = Registry()
    with pytest.raises(SelrosError, match="exactly one of house"):
        registry.create("environment", "ai2thor", {})
    with pytest.raises(SelrosError, match="exactly one of house"):
        registry.create("environment", "ai2thor", {"house": "a.json", "scene_name": "FloorPlan1"})
    with pytest.raises(SelrosError, match="map_source 'house' needs a house file"):
        registry.create("environment", "ai2thor", {"scene_name": "FloorPlan1", "map_source": "house"})
    with pytest.raises(SelrosError, match="valid keys"):
        registry.create("environment", "ai2thor", {"scene_name": "FloorPlan1", "gridsize": 0.1})


def point(x, z, y=0.0):
    return {"x": x, "y": y, "z": z}


def house_walls(room, corners):
    walls = []
    for (x0, z0), (x1, z1) in zip(corners, corners[1:] + corners[:1]):
        walls.append({"id": f"wall|{room}|{x0:.2f}|{z0:.2f}|{x1:.2f}|{z1:.2f}", "roomId": f"room|{room}",
                      "polygon": [point(x0, z0), point(x1, z1), point(x0, z0, 2.5), point(x1, z1, 2.5)]})
    return walls


KITCHEN = [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0)]
LIVING = [(4.0, 0.0), (8.0, 0.0), (8.0, 3.0), (4.0, 3.0)]


def two_room_house():
    """A ProcTHOR house: kitchen x 0..4, living room x 4..8 (z 0..3), a door at z 1..2 in the wall x = 4."""
    walls = house_walls(1, KITCHEN) + house_walls(2, LIVING)
    shared = "wall|1|4.00|0.00|4.00|3.00"
    return {"rooms": [{"id": "room|1", "roomType": "Kitchen", "floorPolygon": [point(x, z) for x, z in KITCHEN]},
                      {"id": "room|2", "roomType": "LivingRoom", "floorPolygon": [point(x, z) for x, z in LIVING]}],
            "walls": walls,
            "doors": [{"id": "door|1|2", "room0": "room|1", "room1": "room|2", "wall0": shared,
                       "wall1": shared.replace("|1|", "|2|"), "holePolygon": [point(1.0, 0.0), point(2.0, 0.0, 2.1)]}],
            "windows": [], "objects": [], "metadata": {"schema": "1.0.0"}}


def two_room_reachable():
    rooms = [(x, z) for x in np.arange(0.25, 7.76, 0.25) for z in np.arange(0.25, 2.76, 0.25) if abs(x - 4.0) > 0.2]
    return rooms + [(4.0, 1.25), (4.0, 1.5), (4.0, 1.75)]


def test_house_ground_truth_is_resampled_onto_the_reachable_map():
    controller = FakeController([], reachable_xz=two_room_reachable())
    house = two_room_house()
    scene = scene_from_controller(controller, params(scene_name=None, house="two.json", top_view=False), house, "two")
    truth = scene.ground_truth
    assert truth.labels.shape == scene.map.shape
    assert sorted(truth.types.values()) == ["Kitchen", "LivingRoom"]
    kitchen = next(k for k, v in truth.types.items() if v == "Kitchen")
    living = next(k for k, v in truth.types.items() if v == "LivingRoom")
    for x, z, expected in [(1.0, 1.0, kitchen), (3.5, 2.5, kitchen), (5.0, 1.0, living), (7.5, 0.5, living)]:
        assert scene.map.cells[scene.map.world_to_pixel(x, z)] == FREE
        assert truth.labels[scene.map.world_to_pixel(x, z)] == expected, (x, z)
    # the map is the reachable grid, not the house's
    assert scene.map.free.sum() == len(controller.reachable) * 25


def test_house_map_source_uses_the_procthor_reader_s_map():
    controller = FakeController([], reachable_xz=two_room_reachable())
    house = two_room_house()
    scene = scene_from_controller(controller, params(scene_name=None, house="two.json", map_source="house",
                                                     top_view=False), house, "two")
    reader = house_to_scene(house, resolution=0.05, house_id="two")
    assert np.array_equal(scene.map.cells, reader.map.cells) and scene.map.origin == reader.map.origin
    assert np.array_equal(scene.ground_truth.labels, reader.ground_truth.labels)
    assert scene.ground_truth.types == reader.ground_truth.types


def test_read_house_uses_the_procthor_reader_s_files_and_ids(tmp_path):
    import gzip
    import json

    houses = [{"rooms": [{"id": f"room|{i}"}], "walls": []} for i in range(3)]
    (tmp_path / "one.json").write_text(json.dumps(houses[0]))
    (tmp_path / "many.jsonl").write_text("".join(json.dumps(h) + "\n" for h in houses))
    with gzip.open(tmp_path / "many.jsonl.gz", "wt") as handle:
        handle.write("".join(json.dumps(h) + "\n" for h in houses))
    assert read_house(tmp_path / "one.json") == ("one", houses[0])
    assert read_house(tmp_path / "many.jsonl", 2) == ("many-2", houses[2])
    assert read_house(tmp_path / "many.jsonl.gz", 1) == ("many-1", houses[1])
    with pytest.raises(SelrosError, match="has 3 house\\(s\\); house_index 3 is not among 0 to 2"):
        read_house(tmp_path / "many.jsonl", 3)
    with pytest.raises(SelrosError, match="does not exist"):
        read_house(tmp_path / "none.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(SelrosError, match="not valid JSON"):
        read_house(tmp_path / "bad.json")
    (tmp_path / "list.json").write_text("[1, 2]")
    with pytest.raises(SelrosError, match="no 'rooms' list"):
        read_house(tmp_path / "list.json")


def test_pipeline_observes_each_segment_through_the_simulator():
    from selros_core.interpret import RoomInfoInterpreter
    from selros_core.merge import AdjacencyMerger
    from selros_core.pipeline import Pipeline

    objects = [thor_object("Fridge|1", "Fridge", 0.5, 1.5), thor_object("Stove|1", "StoveBurner", 2.0, 2.9),
               thor_object("Sofa|1", "Sofa", 7.5, 1.5), thor_object("Television|1", "Television", 6.0, 0.1)]
    controller = FakeController(objects, reachable_xz=two_room_reachable())
    scene = scene_from_controller(controller, params(scene_name=None, house="two.json", top_view=False),
                                  two_room_house(), "two")
    scene.segmentation = scene.ground_truth.labels
    pipeline = Pipeline(segmenter=None, interpreter=RoomInfoInterpreter(), merger=AdjacencyMerger(),
                        detector=ThorMetadataDetector(ThorMetadataDetector.Params(source="visible", min_pixels=0)))
    result = pipeline.run(scene)
    # the fake has no occlusion; its visibility flag holds within 2 m of the room centres (2, 1.5) and (6, 1.5)
    by_type = {scene.ground_truth.types[seg]: labels for seg, labels in result.objects.items()}
    assert by_type == {"Kitchen": ["Fridge", "StoveBurner"], "LivingRoom": ["Sofa", "Television"]}
    teleports = [arguments for action, arguments in controller.calls if action == "TeleportFull"]
    assert len(teleports) == 8
