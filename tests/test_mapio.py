import cv2
import numpy as np
import pytest
import yaml

from selros_core import FREE, OCCUPIED, UNKNOWN, OccupancyMap, SelrosError
from selros_core.mapio import colorize, load_map, read_label_image, save_labels, save_map


def _grey_map():
    grey = np.full((20, 30), 254, np.uint8)
    grey[:, :2] = 0
    grey[15:, 20:] = 205
    return grey


def test_png_and_pgm_round_trip(tmp_path):
    for suffix in (".png", ".pgm"):
        path = tmp_path / f"map{suffix}"
        cv2.imwrite(str(path), _grey_map())
        occupancy = load_map(path, resolution=0.05)
        assert occupancy.resolution == 0.05
        assert (occupancy.cells[:, :2] == OCCUPIED).all()
        assert (occupancy.cells[15:, 20:] == UNKNOWN).all()
        assert (occupancy.cells[:15, 2:] == FREE).all()


def test_an_image_without_yaml_is_free_only_where_nearly_white(tmp_path):
    grey = _grey_map()
    grey[:, 2:4] = 230  # a drawn plan's anti-aliased wall edge, light grey: free to map_server's defaults
    cv2.imwrite(str(tmp_path / "plan.png"), grey)
    assert not (load_map(tmp_path / "plan.png", resolution=0.05).cells[:, 2:4] == FREE).any()
    (tmp_path / "plan.yaml").write_text("image: plan.png\nresolution: 0.05\n")  # a YAML keeps map_server's
    assert (load_map(tmp_path / "plan.yaml").cells[:, 2:4] == FREE).all()


def test_map_server_yaml_round_trip_with_origin(tmp_path):
    cells = np.zeros((20, 30), np.uint8)
    cells[:, :2] = OCCUPIED
    cells[15:, 20:] = UNKNOWN
    original = OccupancyMap(cells=cells, resolution=0.1, origin=(-1.5, 2.0, 0.0))
    save_map(original, tmp_path / "map.yaml")
    loaded = load_map(tmp_path / "map.yaml")
    assert np.array_equal(loaded.cells, original.cells)
    assert loaded.origin == (-1.5, 2.0, 0.0) and loaded.resolution == 0.1
    # the lower-left pixel's centre is half a cell from the origin
    assert loaded.pixel_to_world(19, 0) == pytest.approx((-1.45, 2.05))
    assert loaded.world_to_pixel(-1.45, 2.05) == (19, 0)


def test_yaml_negate_and_thresholds(tmp_path):
    grey = np.zeros((10, 10), np.uint8)
    grey[:, 5:] = 255
    cv2.imwrite(str(tmp_path / "m.pgm"), grey)
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"image": "m.pgm", "resolution": 0.05, "negate": 1,
                                                      "origin": [0, 0, 0]}))
    occupancy = load_map(tmp_path / "m.yaml")
    assert (occupancy.cells[:, :5] == FREE).all() and (occupancy.cells[:, 5:] == OCCUPIED).all()


def test_yaml_modes_of_map_server(tmp_path):
    grey = np.array([[0, 10, 30, 100, 255, 205]], np.uint8).repeat(4, axis=0)
    cv2.imwrite(str(tmp_path / "m.pgm"), grey)

    def cells(mode):
        (tmp_path / "m.yaml").write_text(yaml.safe_dump({"image": "m.pgm", "resolution": 0.05, "mode": mode}))
        return load_map(tmp_path / "m.yaml").cells[0].tolist()

    trinary = [OCCUPIED, OCCUPIED, OCCUPIED, UNKNOWN, FREE, UNKNOWN]  # dark is occupied, 205 unknown
    assert cells("trinary") == cells("scale") == trinary
    assert cells("raw") == [FREE, FREE, UNKNOWN, OCCUPIED, UNKNOWN, UNKNOWN]  # percent; above 100 unknown
    with pytest.raises(SelrosError, match="mode must be one of map_server's modes trinary, scale, raw, got 'binary'"):
        cells("binary")


@pytest.mark.parametrize("content, message", [
    (None, "does not exist"),
    (b"", "is empty"),
    (b"not an image at all", "not a readable image"),
])
def test_bad_map_files(tmp_path, content, message):
    path = tmp_path / "map.png"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(SelrosError, match=message):
        load_map(path, resolution=0.05)


def test_all_occupied_and_bad_resolution(tmp_path):
    path = tmp_path / "black.png"
    cv2.imwrite(str(path), np.zeros((10, 10), np.uint8))
    with pytest.raises(SelrosError, match="no free space"):
        load_map(path, resolution=0.05)
    cv2.imwrite(str(path), np.full((10, 10), 255, np.uint8))
    with pytest.raises(SelrosError, match="positive number"):
        load_map(path, resolution=0)
    with pytest.raises(SelrosError, match="without a resolution"):
        load_map(path)
    (tmp_path / "m.yaml").write_text("image: black.png\nresolution: 0\n")
    with pytest.raises(SelrosError, match="positive number"):
        load_map(tmp_path / "m.yaml")


def test_labels_round_trip_16_bit_with_preview(tmp_path):
    labels = np.zeros((5, 7), np.int32)
    labels[1:3, 1:3] = 1
    labels[3:, 4:] = 300
    save_labels(labels, tmp_path / "s.png")
    raw = cv2.imread(str(tmp_path / "s.png"), cv2.IMREAD_UNCHANGED)
    assert raw.dtype == np.uint16 and raw.ndim == 2
    assert np.array_equal(read_label_image(tmp_path / "s.png"), labels)
    assert (tmp_path / "s_preview.png").exists()
    preview = colorize(labels)
    assert (preview[0, 0] == 0).all() and not (preview[1, 1] == preview[4, 5]).all()


def test_colour_images_drop_noise_white_and_blue_dots(tmp_path):
    bgr = np.zeros((40, 40, 3), np.uint8)
    bgr[:20, :] = (10, 200, 30)
    bgr[20:, :] = (200, 10, 30)
    bgr[5:7, 5:7] = (255, 0, 0)  # centre dot
    bgr[30:32, 30:32] = (255, 255, 255)  # unsegmented free space
    bgr[25, 25] = (11, 201, 31)  # anti-aliasing speck
    path = tmp_path / "c.png"
    cv2.imwrite(str(path), bgr)
    labels = read_label_image(path, min_pixels=10)
    assert sorted(np.unique(labels)) == [0, 1, 2]
    assert labels[5, 5] == 0 and labels[30, 30] == 0 and labels[25, 25] == 0
    assert len(np.unique(labels[:20][labels[:20] > 0])) == 1


def test_pixel_centres_turn_with_the_origin_yaw_and_back():
    occupancy = OccupancyMap(cells=np.zeros((3, 4), np.uint8), resolution=0.5, origin=(1.0, 2.0, np.pi / 2))
    # bottom-left pixel: 0.25 m along the map's x axis (world +y) and 0.25 m along its y axis (world -x)
    assert occupancy.pixel_to_world(2, 0) == pytest.approx((0.75, 2.25))
    assert occupancy.pixel_to_world(0, 3) == pytest.approx((-0.25, 3.75))
    rows, cols = np.meshgrid(np.arange(3), np.arange(4), indexing="ij")
    xs, ys = occupancy.pixel_to_world(rows, cols)
    assert [occupancy.world_to_pixel(x, y) for x, y in zip(xs.ravel(), ys.ravel())] == \
        list(zip(rows.ravel().tolist(), cols.ravel().tolist()))


def test_ros_occupancy_grid_rows_start_at_the_bottom():
    from selros_core.mapio import from_ros_occupancy_grid

    width, height = 4, 3
    data = [0] * 4 + [100] * 4 + [-1] * 4  # bottom row free, middle occupied, top unknown
    occupancy = from_ros_occupancy_grid(data, width, height, 0.5, origin=(1.0, 2.0, 0.0))
    assert (occupancy.cells[2] == FREE).all() and (occupancy.cells[1] == OCCUPIED).all()
    assert (occupancy.cells[0] == UNKNOWN).all()
    assert occupancy.pixel_to_world(2, 0) == pytest.approx((1.25, 2.25))
    with pytest.raises(SelrosError, match="has 12 cells but width x height is 15"):
        from_ros_occupancy_grid(data, 5, 3, 0.5)
    wrapped = from_ros_occupancy_grid([0, 101, 255, -5], 2, 2, 0.5)  # int8 -1 read as uint8 is 255: unknown
    assert (wrapped.cells[1] == [FREE, UNKNOWN]).all() and (wrapped.cells[0] == UNKNOWN).all()


@pytest.mark.parametrize(("call", "message"), [
    (lambda grid: grid([0] * 4, 2, 2, 0.05, (float("nan"), 0.0, 0.0)),
     "origin must be three finite numbers (x, y, yaw), got (nan, 0.0, 0.0)"),
    (lambda grid: grid([0] * 4, 2, 2, 0.0), "resolution must be a positive number of metres per pixel from 0.0001"),
    (lambda grid: grid([0] * 4, 2, 2, 1e6), "resolution must be a positive number of metres per pixel from 0.0001"),
    (lambda grid: grid([0] * 4, -2, -2, 0.05), "the grid is -2 x -2 cells; width and height must be positive"),
    (lambda grid: grid([0] * 4, 2, 2, 0.05, {"position": {"x": 0}}), "grid_from_message reads a whole message"),
    (lambda grid: OccupancyMap.from_free(np.ones((3, 3), bool), 0.05, origin=(0.0, float("inf"), 0.0)),
     "occupancy map: origin: origin must be three finite numbers"),
    (lambda grid: OccupancyMap.from_free(np.ones((0, 0), bool), 0.05), "occupancy map: cells: cells must be a non-empty"),
    (lambda grid: OccupancyMap.from_free(np.ones((3, 3), bool), float("nan")),
     "occupancy map: resolution: Input should be a finite number"),
])
def test_maps_built_in_code_refuse_bad_fields_with_one_selros_error(call, message):
    from selros_core.mapio import from_ros_occupancy_grid

    with pytest.raises(SelrosError) as caught:
        call(from_ros_occupancy_grid)
    assert message in str(caught.value) and "\n" not in str(caught.value)
