import cv2
import numpy as np
import pytest
from selros_core import FREE, SelrosError, default_registry
from selros_environments.procthor import AssetDatabase, Asset, house_to_scene
from selros_environments.reachable import Lattice, ReachableGrid, lattice_cells, reachable_lattice
from selros_environments.simulator import generate_home


def point(x, z, y=0.0):
    return {"x": x, "y": y, "z": z}


def wall(wall_id, a, b):
    return {"id": wall_id, "polygon": [point(*a), point(*b), point(*a, 2.5), point(*b, 2.5)]}


def two_room_house(door_width=1.0):
    """Rooms 0-4 m and 4-8 m along x, 3 m deep; a door of ``door_width`` from z = 1 in the wall x = 4; a box
    of 1 x 1 m standing at (6, 1.5)."""
    corners = [[(0, 0), (4, 0), (4, 3), (0, 3)], [(4, 0), (8, 0), (8, 3), (4, 3)]]
    walls = [wall(f"w{r}{i}", c[i], c[(i + 1) % 4]) for r, c in enumerate(corners) for i in range(4)]
    return {
        "rooms": [{"id": f"room|{r}", "roomType": t, "floorPolygon": [point(*p) for p in c]}
                  for r, (t, c) in enumerate(zip(("Kitchen", "Bedroom"), corners))],
        "walls": walls,
        "doors": [{"id": "door", "wall0": "w01", "holePolygon": [point(1.0, 0), point(1.0 + door_width, 0, 2.1)]}],
        "objects": [{"id": "box", "assetId": "Box_1", "position": point(6.0, 1.5, 0.5), "rotation": point(0, 0)}],
    }


ASSETS = AssetDatabase({"Box_1": Asset("Box", (1.0, 1.0, 1.0))})
GRID = ReachableGrid(grid_size=0.25, agent_radius=0.2)


def free_at(scene, x, y):
    return scene.map.cells[scene.map.world_to_pixel(x, y)] == FREE


def test_reachable_house_is_blocky_without_walls_and_reaches_both_rooms():
    scene = house_to_scene(two_room_house(), resolution=0.05, assets=ASSETS, reachable=GRID)
    free = scene.map.cells == FREE
    # cells of 0.25 m = 5 pixels, aligned to x, y = (k + 0.5) * 0.25: every 5 x 5 block is all free or all not
    x0, y0 = scene.map.origin[:2]
    col = int(round((0.125 - x0) / 0.05))
    row = scene.map.shape[0] - int(round((0.125 - y0) / 0.05))
    blocks = free[row % 5:, col % 5:]
    blocks = blocks[: blocks.shape[0] // 5 * 5, : blocks.shape[1] // 5 * 5].reshape(
        blocks.shape[0] // 5, 5, blocks.shape[1] // 5, 5)
    assert np.all(blocks.all(axis=(1, 3)) == blocks.any(axis=(1, 3)))
    # the agent stands 0.2 m off the wall x = 0 (whose face is at 0.05 m): no cell comes nearer than 0.125 m
    assert free_at(scene, 0.55, 1.5) and not free_at(scene, 0.1, 1.5)
    # the shared wall is not crossed but through the door; both rooms are one reachable piece
    assert not free_at(scene, 4.0, 0.5) and not free_at(scene, 4.0, 2.5) and free_at(scene, 4.0, 1.5)
    assert cv2.connectedComponents(free.astype(np.uint8), connectivity=4)[0] == 2
    assert scene.ground_truth.types == {1: "Kitchen", 2: "Bedroom"}
    assert np.array_equal(scene.ground_truth.labels > 0, free)
    # the box is furniture: the agent cannot stand in it unless furniture is left out of the map
    assert not free_at(scene, 6.0, 1.5)
    empty = house_to_scene(two_room_house(), resolution=0.05, assets=ASSETS, reachable=GRID, furniture_in_map=False)
    assert free_at(empty, 6.0, 1.5)
    assert [o.type for o in empty.world_objects] == ["Box"]


def test_a_room_behind_a_door_too_narrow_for_the_agent_is_not_reachable():
    scene = house_to_scene(two_room_house(door_width=0.3), resolution=0.05, assets=ASSETS, reachable=GRID)
    assert list(scene.ground_truth.types.values()) == ["Kitchen"]  # the larger piece: the bedroom has the box
    assert any("room|1 (Bedroom) has no reachable cell" in s for s in scene.skipped)
    assert not (scene.map.cells == FREE)[:, scene.map.world_to_pixel(4.5, 1.5)[1]:].any()


def test_lattice_on_arrays():
    passable = np.zeros((40, 60), bool)  # 2 x 3 m at 0.05 m/px, origin (0, 0)
    passable[5:35, 5:25] = True
    passable[5:35, 35:55] = True  # a second, separate room
    passable[18:22, 25:35] = True  # a 0.2 m wide corridor: too narrow for a 0.2 m radius agent
    lattice = reachable_lattice(passable, 0.05, (0.0, 0.0), 0.25, 0.2)
    xs = lattice.positions()[:, 0]
    assert xs.min() >= 0.25 and xs.max() <= 1.25  # only the left room, by the size of its lattice
    wide = passable.copy()
    wide[10:30, 25:35] = True
    both = reachable_lattice(wide, 0.05, (0.0, 0.0), 0.25, 0.2)
    assert both.reachable.sum() > lattice.reachable.sum() and both.positions()[:, 0].max() >= 2.0
    cells = lattice_cells(Lattice(np.array([[True]]), 2, 2, 0.25), (20, 20), 0.05, (0.0, 0.0))
    rows, cols = np.nonzero(cells)
    # the point (0.5, 0.5) covers [0.375, 0.625) each way: columns 7-11, rows 8-12 of a 1 x 1 m map
    assert cells.sum() == 25 and (cols.min(), cols.max(), rows.min(), rows.max()) == (7, 11, 8, 12)


def test_environment_params_select_the_reachable_raster():
    registry = default_registry()
    scene = registry.create("environment", "home-simulator",
                            {"seed": 4, "raster": "reachable", "resolution": 0.25}).load()
    assert scene.meta["raster"]["kind"] == "reachable" and scene.map.resolution == 0.25
    fine = generate_home(4, resolution=0.25)
    assert (scene.map.cells == FREE).sum() < (fine.map.cells == FREE).sum()
    with pytest.raises(SelrosError, match="environment.params.raster: Input should be 'fine' or 'reachable'"):
        registry.create("environment", "home-simulator", {"raster": "blocky"})
    with pytest.raises(SelrosError, match="environment.params.wall_thickness: Input should be less than or equal to 0.5"):
        registry.create("environment", "home-simulator", {"wall_thickness": 50})  # metres, not centimetres
    with pytest.raises(SelrosError, match="environment.params.seed: Input should be greater than or equal to 0"):
        registry.create("environment", "home-simulator", {"seed": -1})
    procthor = registry.load_class("environment", "procthor")
    assert procthor.Params(path="x.json", raster="reachable", furniture_in_map=False).reachable_grid() == GRID
    assert procthor.Params(path="x.json").reachable_grid() is None


def test_visibility_on_a_reachable_map_sees_past_cells_the_agent_cannot_stand_in():
    from selros_core import View
    from selros_environments.visibility import visible_objects

    fine = house_to_scene(two_room_house(), resolution=0.05, assets=ASSETS)
    blocky = house_to_scene(two_room_house(), resolution=0.05, assets=ASSETS, reachable=GRID)
    view = View(x=2.0, y=1.5, heading=0.0)  # in the kitchen, looking through the door at the box
    assert visible_objects(fine, view) == visible_objects(blocky, view) == [0]
    assert visible_objects(blocky, View(x=2.0, y=1.5, heading=180.0)) == []
