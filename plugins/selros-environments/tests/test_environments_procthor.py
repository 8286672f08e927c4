import copy
import gzip
import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from selros_core import FREE, OCCUPIED, UNKNOWN, SelrosError, default_registry
from selros_environments.procthor import AssetDatabase, house_to_scene, iter_houses, load_asset_database, load_house

SHARED = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "procthor"


def point(x, z, y=0.0):
    return {"x": x, "y": y, "z": z}


def wall(room, a, b):
    (x0, z0), (x1, z1) = a, b
    return {"id": f"wall|{room}|{x0:.2f}|{z0:.2f}|{x1:.2f}|{z1:.2f}", "roomId": f"room|{room}",
            "polygon": [point(x0, z0), point(x1, z1), point(x0, z0, 2.5), point(x1, z1, 2.5)]}


def room_walls(room, corners):
    return [wall(room, corners[i], corners[(i + 1) % len(corners)]) for i in range(len(corners))]


def obj(object_id, asset, x, z, y=0.5, yaw=0.0, children=()):
    return {"id": object_id, "assetId": asset, "position": {"x": x, "y": y, "z": z},
            "rotation": {"x": 0, "y": yaw, "z": 0}, "children": list(children)}


KITCHEN = [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0), (0.0, 3.0)]
LIVING = [(4.0, 0.0), (8.0, 0.0), (8.0, 3.0), (4.0, 3.0)]


def small_house(width=4.0, depth=3.0, second_room="LivingRoom"):
    """A kitchen and a second room, each ``width`` x ``depth`` m, sharing the wall x = ``width``, a 1 m door in it.

    The defaults give KITCHEN and LIVING; the door runs from z = 1 to 2 m.
    """
    kitchen = [(0.0, 0.0), (width, 0.0), (width, depth), (0.0, depth)]
    second = [(width, 0.0), (2 * width, 0.0), (2 * width, depth), (width, depth)]
    walls = room_walls(1, kitchen) + room_walls(2, second)
    shared = next(w for w in walls if w["roomId"] == "room|1" and w["polygon"][0]["x"] == width
                  and w["polygon"][1]["x"] == width)
    door_start = depth / 2 - 0.5
    return {
        "rooms": [
            {"id": "room|1", "roomType": "Kitchen", "floorPolygon": [point(x, z) for x, z in kitchen]},
            {"id": "room|2", "roomType": second_room, "floorPolygon": [point(x, z) for x, z in second]},
        ],
        "walls": walls,
        # the shared wall of room 1 runs from (width, 0) to (width, depth): a 1 m hole in its middle
        "doors": [{"id": "door|1|2", "room0": "room|1", "room1": "room|2", "wall0": shared["id"],
                   "wall1": shared["id"].replace("|1|", "|2|"),
                   "holePolygon": [point(door_start, 0.0), point(door_start + 1.0, 0.0, 2.1)]}],
        "windows": [],
        "objects": [
            obj("fridge", "Fridge_1", 0.6, 2.5, y=0.98),
            obj("table", "Dining_Table_201_1", 6.0, 1.5, y=0.34, yaw=90.0,
                children=[obj("apple", "Apple_1", 6.0, 1.5, y=0.74)]),
            obj("painting", "Wall_Decor_Painting_1", 7.98, 1.5, y=1.6, yaw=270.0),
        ],
        "metadata": {"schema": "1.0.0"},
    }


def cell(scene, x, z):
    return scene.map.cells[scene.map.world_to_pixel(x, z)]


def test_small_house_map_ground_truth_and_objects():
    scene = house_to_scene(small_house(), house_id="small")
    assert scene.skipped == []
    assert scene.map.resolution == 0.02
    gt = scene.ground_truth
    assert gt.types == {1: "Kitchen", 2: "LivingRoom"}
    assert np.array_equal(gt.labels > 0, scene.map.cells == FREE)
    # room areas: 12 m2 each minus walls and furniture
    kitchen_area = (gt.labels == 1).sum() * 0.02 ** 2
    assert 10.0 < kitchen_area < 12.0
    # walls are occupied and thick, the door is open, outside is unknown
    assert cell(scene, 4.0, 0.5) == OCCUPIED and cell(scene, 4.04, 0.5) == OCCUPIED
    assert cell(scene, 4.0, 1.5) == FREE
    assert cell(scene, 4.0, 2.5) == OCCUPIED
    assert cell(scene, -0.2, 1.5) == UNKNOWN
    count, _ = cv2.connectedComponents((scene.map.cells == FREE).astype(np.uint8), connectivity=4)
    assert count - 1 == 1
    # furniture footprints are obstacles; the table is rotated by 90 degrees (1.78 m along z)
    assert cell(scene, 0.6, 2.5) == OCCUPIED
    assert cell(scene, 6.0, 2.2) == OCCUPIED and cell(scene, 6.6, 1.5) == FREE
    objects = {o.id: o for o in scene.world_objects}
    assert set(objects) == {"fridge", "table", "apple", "painting"}
    assert objects["table"].type == "DiningTable" and objects["table"].room == "room|2"
    assert objects["fridge"].room == "room|1" and objects["fridge"].obstacle
    # a child on a receptacle and an object hanging on the wall are not obstacles
    assert not objects["apple"].obstacle and objects["apple"].room == "room|2"
    assert not objects["painting"].obstacle
    assert (objects["apple"].x, objects["apple"].y) == (6.0, 1.5)


def test_closed_doors_leave_the_wall():
    house = small_house()
    house["doors"][0]["openness"] = 0
    assert cell(house_to_scene(house), 4.0, 1.5) == OCCUPIED
    house["doors"][0]["openness"] = 1
    assert cell(house_to_scene(house), 4.0, 1.5) == FREE


def test_resolution_and_wall_thickness_are_parameters():
    coarse = house_to_scene(small_house(), resolution=0.05, wall_thickness=0.3)
    assert coarse.map.resolution == 0.05
    assert cell(coarse, 4.12, 0.5) == OCCUPIED
    fine = house_to_scene(small_house(), resolution=0.05, wall_thickness=0.1)
    assert cell(fine, 4.12, 0.5) == FREE


def test_bad_input_is_read_as_far_as_possible_and_reported():
    house = small_house()
    house["rooms"].append({"id": "room|3", "roomType": "Bedroom"})  # no floor polygon
    house["rooms"].append({"id": "room|4", "roomType": "Bathroom", "floorPolygon": [
        point(8, 0), point(10, 3), point(10, 0), point(8, 3)]})  # a bow tie
    house["rooms"].append({"id": "room|5", "roomType": "Hallway", "floorPolygon": [
        point(0, 3), point(8, 3), point(8, 4.5), point(0, 4.5)]})
    house["objects"].append(obj("mystery", "Fancy_Sofa_77", 2.0, 1.5, y=0.4))
    house["objects"].append(obj("lost", "Apple_1", 20.0, 20.0))
    house["doors"].append({"id": "door|broken", "wall0": "wall|nowhere"})
    scene = house_to_scene(house, house_id="bad")
    report = "\n".join(scene.skipped)
    assert "room|3: no floorPolygon" in report
    assert "room|4: floorPolygon is self-intersecting" in report
    assert "room|5: room type 'Hallway'" in report
    assert "unknown asset id 'Fancy_Sofa_77'" in report and "'Sofa'" in report
    assert "lost (Apple)" in report and "outside every room" in report
    assert "door|broken" in report
    # what could be read is there: two typed rooms in the ground truth, the hallway floor in the map
    assert scene.ground_truth.types == {1: "Kitchen", 2: "LivingRoom"}
    assert cell(scene, 4.0, 3.8) == FREE
    mystery = next(o for o in scene.world_objects if o.id == "mystery")
    assert mystery.type == "Sofa" and mystery.obstacle and cell(scene, 2.0, 1.5) == OCCUPIED


def test_malformed_fields_are_reported_not_raised():
    house = small_house()
    house["objects"][0]["position"] = {"x": float("nan"), "y": 0.5, "z": 1.0}
    house["objects"][1]["children"] = {"not": "a list"}
    house["objects"][2]["rotation"] = 7
    house["objects"].append("a string")
    house["walls"][0]["polygon"] = 3
    house["doors"][0]["holePolygon"] = [None, None]
    house["windows"] = "ignored"
    house["metadata"] = ["odd"]
    scene = house_to_scene(house, house_id="malformed")
    report = "\n".join(scene.skipped)
    assert "object fridge (Fridge_1): no numeric position" in report
    assert "object table: children is a dict, not a list" in report
    assert "object painting (Wall_Decor_Painting_1): no numeric position and rotation" in report
    assert "object entry 'a string' is not an object" in report
    assert f"wall {house['walls'][0]['id']}: unreadable polygon" in report
    assert "door door|1|2: needs wall0 and a holePolygon" in report
    assert {o.id for o in scene.world_objects} == {"table"}
    assert scene.ground_truth.types == {1: "Kitchen", 2: "LivingRoom"}
    house["objects"] = {"not": "a list"}
    assert "objects is a dict, not a list; left out" in house_to_scene(house).skipped


def test_house_without_usable_rooms_is_one_clear_error():
    with pytest.raises(SelrosError, match="no usable room"):
        house_to_scene({"rooms": [{"id": "room|1"}], "objects": []}, house_id="empty")
    with pytest.raises(SelrosError, match="not a ProcTHOR house"):
        house_to_scene(["not", "a", "house"])


def test_json_and_jsonl_gz_files(tmp_path):
    house = small_house()
    single = tmp_path / "one.json"
    single.write_text(json.dumps(house))
    other = copy.deepcopy(house)
    other["rooms"][1]["roomType"] = "Bedroom"
    lines = tmp_path / "many.jsonl.gz"
    with gzip.open(lines, "wt") as handle:
        handle.write(json.dumps(house) + "\n" + json.dumps(other) + "\n")
    assert [i for i, _ in iter_houses(single)] == ["one"]
    assert [i for i, _ in iter_houses(lines)] == ["many-0", "many-1"]
    second = load_house(lines, 1)
    assert second.id == "many-1" and second.ground_truth.types == {1: "Kitchen", 2: "Bedroom"}
    with pytest.raises(SelrosError, match="index 5"):
        load_house(lines, 5)
    broken = tmp_path / "broken.jsonl"
    broken.write_text(json.dumps(house) + "\n{not json\n")
    with pytest.raises(SelrosError, match="line 2 is not valid JSON"):
        list(iter_houses(broken))
    with pytest.raises(SelrosError, match="does not exist"):
        list(iter_houses(tmp_path / "missing.jsonl"))


def test_environment_plugin_and_own_asset_database(tmp_path):
    house = small_house()
    path = tmp_path / "house.json"
    path.write_text(json.dumps(house))
    database = tmp_path / "assets.json"
    database.write_text(json.dumps({"Fridge": [{"assetId": "Fridge_1", "objectType": "Fridge",
                                                "boundingBox": {"x": 2.0, "y": 2.0, "z": 1.0}}]}))
    registry = default_registry()
    scene = registry.create("environment", "procthor", {"path": str(path), "asset_database": str(database)}).load()
    assert cell(scene, 1.5, 2.5) == OCCUPIED  # the 2 m wide fridge of this database
    assert sum("unknown asset id" in s for s in scene.skipped) == 3
    with pytest.raises(SelrosError, match="params.path"):
        registry.create("environment", "procthor", {}).load()
    with pytest.raises(SelrosError, match="asset database"):
        load_asset_database(str(tmp_path / "nothing.json"))


def test_unknown_asset_type_guess_uses_known_types():
    assets = AssetDatabase.from_json({"ArmChair": [{"assetId": "Armchair_1", "objectType": "ArmChair",
                                                    "boundingBox": {"x": 0.9, "y": 1.0, "z": 0.8}}]})
    guessed, known = assets.lookup("RoboTHOR_armchair_pello_v")
    assert not known and guessed.object_type == "ArmChair" and guessed.size == (0.9, 1.0, 0.8)
    other, _ = assets.lookup("Garden_Gnome_3")
    assert other.object_type == "GardenGnome" and other.size == (0.5, 0.5, 0.5)


@pytest.mark.skipif(not (SHARED / "tiny-val.jsonl.gz").exists(), reason="shared ProcTHOR houses not present")
def test_real_procthor_houses_read_cleanly():
    for house_id, house in list(iter_houses(SHARED / "tiny-val.jsonl.gz"))[:5]:
        scene = house_to_scene(house, house_id=house_id)
        assert scene.skipped == []
        assert set(scene.ground_truth.types.values()) <= {"Kitchen", "LivingRoom", "Bedroom", "Bathroom"}
        assert all(o.room is not None for o in scene.world_objects)
        count, _ = cv2.connectedComponents((scene.map.cells == FREE).astype(np.uint8), connectivity=8)
        assert count - 1 >= 1


def test_procthor_example_recipe_names_the_rooms_of_a_small_house():
    from selros_core.pipeline import Pipeline
    from selros_core.recipe import load_recipe

    # rooms of ProcTHOR's usual size (20 m2); see docs/semantic.md for two 12 m2 rooms behind a door
    house = small_house(width=5.0, depth=4.0, second_room="Bedroom")
    house["objects"] = [obj("fridge", "Fridge_1", 0.6, 3.5, y=0.98),
                        obj("bed", "Bed_1", 8.6, 2.0, y=0.45, yaw=90.0,
                            children=[obj("pillow", "RoboTHOR_pillow_dvala_v", 9.4, 2.0, y=0.95)]),
                        obj("dresser", "Dresser_205_1", 7.0, 3.8, y=0.35, yaw=180.0)]
    scene = house_to_scene(house, house_id="two-rooms")
    recipe = load_recipe(Path(__file__).resolve().parents[3] / "examples" / "procthor.yaml")
    result = Pipeline.from_recipe(recipe).run(scene)
    labels = result.segmentation.labels
    kitchen = int(labels[scene.map.world_to_pixel(2.5, 2.0)])
    bedroom = int(labels[scene.map.world_to_pixel(6.0, 1.0)])
    assert result.semantic.labels[kitchen] == "Kitchen1"
    assert result.semantic.labels[bedroom] == "Bedroom1"
    # the bed is seen through the door from the kitchen, but counted where it stands
    assert "Bed" in result.observations[bedroom].objects
    assert result.observations[kitchen].seen_elsewhere[bedroom]["Bed"] >= 1
    assert all("Bed" not in result.observations[s].objects for s in result.observations if s != bedroom)
    assert result.metrics["accuracy"] == 1.0 and result.metrics["iou"] > 0.9
