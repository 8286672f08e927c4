"""Pure geometry between SeLRoS's map frame and AI2-THOR's (Unity's) world frame.

SeLRoS works in a right-handed 2D world frame: x to the right, y up, headings in
degrees counter-clockwise from +x. AI2-THOR (Unity) is left-handed with y up; the
floor is its x/z plane, and an agent's yaw (rotation about y) is measured in
degrees clockwise, seen from above, from +z (yaw 0 faces +z, yaw 90 faces +x).

SeLRoS map (x, y) is AI2-THOR (x, z): seen from above with +x to the right, +z
points up the image, so this is a rotation-free, mirror-free identification and
ProcTHOR floor polygons ((x, z) vertices) keep their shape. A heading ``h`` faces
the map direction (cos h, sin h) = AI2-THOR (x, z); a yaw ``r`` faces
(sin r, cos r). Equal directions give ``r = 90 - h`` (mod 360).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from selros_core import OccupancyMap, SelrosError


def heading_to_thor_yaw(heading: float) -> float:
    """AI2-THOR agent yaw (degrees, clockwise from +z) facing a SeLRoS heading.

    Parameters
    ----------
    heading : float
        Degrees counter-clockwise from map +x (= AI2-THOR +x).

    Returns
    -------
    float
        Yaw in [0, 360): heading 0 -> 90, 90 -> 0, 180 -> 270, 270 -> 180.
    """
    return float((90.0 - heading) % 360.0)


def thor_yaw_to_heading(yaw: float) -> float:
    """SeLRoS heading (degrees, counter-clockwise from +x) of an AI2-THOR yaw; inverse of :func:`heading_to_thor_yaw`."""
    return float((90.0 - yaw) % 360.0)


def reachable_array(positions: list[dict]) -> np.ndarray:
    """AI2-THOR reachable positions (``[{"x":, "y":, "z":}, ...]``) as an (N, 3) float array of x, y, z.

    Raises
    ------
    SelrosError
        If the list is empty or an entry lacks x, y or z.
    """
    if not positions:
        raise SelrosError("AI2-THOR returned no reachable positions: the house has no floor the agent can stand on "
                          "(check that the house loaded and that grid_size is smaller than its rooms)")
    try:
        return np.array([[float(p["x"]), float(p["y"]), float(p["z"])] for p in positions], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise SelrosError("AI2-THOR reachable positions must be dicts with numeric x, y and z") from None


def occupancy_from_reachable(xz: np.ndarray, grid_size: float, resolution: float,
                             free_margin: float = 0.0, border: float = 0.5) -> OccupancyMap:
    """Rasterise reachable agent positions into a 2D occupancy map.

    Every reachable position stands for the square grid cell of side ``grid_size``
    centred on it; those cells are FREE, everything else OCCUPIED. Neighbouring
    positions therefore tile a connected free area, and a gap in the grid (a wall,
    a piece of furniture) stays occupied.

    Parameters
    ----------
    xz : (N, 2) array
        Reachable positions, AI2-THOR x and z in metres (= map x, y).
    grid_size : float
        Spacing of the reachable-position grid in metres (the controller's gridSize).
    resolution : float
        Metres per map pixel.
    free_margin : float
        Metres by which each cell is grown on every side, e.g. the agent's radius
        to approximate the true free space instead of the agent centres' space.
    border : float
        Metres of occupied padding around the free area.

    Returns
    -------
    OccupancyMap
        Origin (x, y, 0) at the lower-left corner of the padded extent.
    """
    xz = np.asarray(xz, dtype=float).reshape(-1, 2)
    if xz.size == 0:
        raise SelrosError("cannot build a map from zero reachable positions")
    if grid_size <= 0 or resolution <= 0:
        raise SelrosError(f"grid_size ({grid_size}) and resolution ({resolution}) must be positive metres")
    # Cell edges are computed from integer grid indices, so neighbouring cells share the very same edge
    # pixel even when a cell is not a whole number of pixels (0.25 m at 0.02 m/px): no slivers between them.
    columns = np.rint((xz[:, 0] - xz[:, 0].min()) / grid_size).astype(int)
    rows = np.rint((xz[:, 1].max() - xz[:, 1]) / grid_size).astype(int)
    pad = border + max(free_margin, 0.0)
    margin = int(np.rint(max(free_margin, 0.0) / resolution))

    def edge(index: np.ndarray) -> np.ndarray:
        return np.rint((pad + index * grid_size) / resolution).astype(int)

    width = int(edge(np.array(columns.max() + 1))) + margin + int(np.rint(border / resolution))
    height = int(edge(np.array(rows.max() + 1))) + margin + int(np.rint(border / resolution))
    free = np.zeros((height, width), dtype=bool)
    for r0, r1, c0, c1 in zip(edge(rows) - margin, edge(rows + 1) + margin,
                              edge(columns) - margin, edge(columns + 1) + margin):
        free[r0:r1, c0:c1] = True
    # the left edge of column 0 is at x_min - grid/2; the top edge of row 0 at z_max + grid/2
    left = xz[:, 0].min() - grid_size / 2 - edge(np.array(0)) * resolution
    top = xz[:, 1].max() + grid_size / 2 + edge(np.array(0)) * resolution
    return OccupancyMap.from_free(free, resolution, origin=(float(left), float(top - height * resolution), 0.0))


@dataclass(frozen=True)
class ThorPose:
    """Where the agent is teleported for one view: AI2-THOR position, yaw and camera horizon."""

    x: float
    y: float
    z: float
    yaw: float
    horizon: float
    offset_m: float
    """distance from the requested view position to the reachable position used"""

    def teleport_arguments(self) -> dict:
        """Keyword arguments of the ``TeleportFull`` action for this pose."""
        return {
            "position": {"x": self.x, "y": self.y, "z": self.z},
            "rotation": {"x": 0.0, "y": self.yaw, "z": 0.0},
            "horizon": self.horizon,
            "standing": True,
        }

    def key(self) -> tuple[float, float, float, float, float]:
        """Hashable identity of the pose (rounded to millimetres and tenths of a degree)."""
        return (round(self.x, 3), round(self.y, 3), round(self.z, 3), round(self.yaw, 1), round(self.horizon, 1))


def plan_pose(x: float, y: float, heading: float, reachable: np.ndarray, horizon: float = 0.0) -> ThorPose:
    """The teleport pose for a view at map point (x, y) facing ``heading``.

    The agent can only stand on reachable grid positions, so the view position is
    moved to the nearest one (ties: the first in ``reachable``); its height is the
    one AI2-THOR reported for that position.

    Parameters
    ----------
    x, y : float
        View position in map metres (= AI2-THOR x, z).
    heading : float
        Degrees counter-clockwise from +x.
    reachable : (N, 3) array
        Reachable positions (x, y, z) as from :func:`reachable_array`.
    horizon : float
        Camera pitch in degrees, positive looking down (AI2-THOR's convention).
    """
    reachable = np.asarray(reachable, dtype=float)
    offsets = np.hypot(reachable[:, 0] - x, reachable[:, 2] - y)
    nearest = int(np.argmin(offsets))
    px, py, pz = reachable[nearest]
    return ThorPose(x=float(px), y=float(py), z=float(pz), yaw=heading_to_thor_yaw(heading),
                    horizon=float(horizon), offset_m=float(offsets[nearest]))


def orthographic_extent(camera: dict, width: int, height: int) -> tuple[float, float, float, float]:
    """World extent (x_min, x_max, z_min, z_max) of a top-down orthographic camera's image.

    ``camera`` is what ``GetMapViewCameraProperties`` returns: a camera looking
    straight down (pitch 90, yaw 0) so the image's right is +x and its top is +z;
    ``orthographicSize`` is half the image's height in metres, the width follows
    from the aspect ratio.
    """
    try:
        centre_x = float(camera["position"]["x"])
        centre_z = float(camera["position"]["z"])
        half_height = float(camera["orthographicSize"])
    except (KeyError, TypeError, ValueError):
        raise SelrosError("map view camera properties must hold position.x, position.z and orthographicSize") from None
    half_width = half_height * width / height
    return (centre_x - half_width, centre_x + half_width, centre_z - half_height, centre_z + half_height)


def resample_labels(labels: np.ndarray, source: OccupancyMap, target: OccupancyMap) -> np.ndarray:
    """Nearest-neighbour resampling of a label image from one map's grid onto another's.

    Parameters
    ----------
    labels : (H, W) int array
        Labels on ``source``'s grid (0 = none).
    source, target : OccupancyMap
        The grids (resolution, origin, shape) the labels come from and go to.

    Returns
    -------
    (H', W') int32 array on ``target``'s grid; pixels outside ``source`` get 0.
    """
    rows, cols = np.indices(target.shape)
    x = target.origin[0] + (cols + 0.5) * target.resolution
    y = target.origin[1] + (target.shape[0] - rows - 0.5) * target.resolution
    src_col = np.floor((x - source.origin[0]) / source.resolution).astype(int)
    src_row = np.floor(source.shape[0] - (y - source.origin[1]) / source.resolution).astype(int)
    inside = (src_row >= 0) & (src_row < source.shape[0]) & (src_col >= 0) & (src_col < source.shape[1])
    out = np.zeros(target.shape, dtype=np.int32)
    out[inside] = labels[src_row[inside], src_col[inside]]
    return out
