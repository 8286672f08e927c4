"""Maps the way AI2-THOR's reachable positions give them: a blocky grid of agent positions, no walls drawn.

AI2-THOR's ``GetReachablePositions`` lists the points of a ``gridSize`` lattice
(0.25 m by default) where the agent's capsule stands without touching a wall or an
object, and that it reaches from its start by steps along the lattice. A map drawn
from that list (the SeLRoS release homes 21-25, say) is free where a reachable
position's cell is and nothing else: walls are not drawn, furniture shows as the
lattice cells the agent cannot stand in, and edges are steps of one cell.

:func:`reachable_lattice` finds the reachable positions on a passability mask;
:func:`lattice_cells` draws them as square cells on a map frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

GRID_SIZE_M = 0.25  # AI2-THOR's default gridSize
AGENT_RADIUS_M = 0.2  # about the radius of AI2-THOR's default agent capsule


@dataclass(frozen=True)
class ReachableGrid:
    """How a reachable-position map is made: lattice spacing and agent radius in metres."""

    grid_size: float = GRID_SIZE_M
    agent_radius: float = AGENT_RADIUS_M


@dataclass(frozen=True)
class Lattice:
    """Reachable lattice points: ``reachable[j, i]`` is the point (``(k0 + i) * spacing``, ``(l0 + j) * spacing``)."""

    reachable: np.ndarray
    k0: int
    l0: int
    spacing: float

    def positions(self) -> np.ndarray:
        """(N, 2) world x, y of the reachable points."""
        rows, cols = np.nonzero(self.reachable)
        return np.stack([(self.k0 + cols) * self.spacing, (self.l0 + rows) * self.spacing], axis=1)


def reachable_lattice(passable: np.ndarray, resolution: float, origin: tuple[float, float],
                      grid_size: float = GRID_SIZE_M, agent_radius: float = AGENT_RADIUS_M) -> Lattice:
    """The lattice points an agent of ``agent_radius`` stands on and reaches from the others.

    Parameters
    ----------
    passable : (H, W) bool
        Where the agent's body may be (floor that is neither wall nor obstacle); row 0 is the top.
    resolution : float
        Metres per pixel of ``passable``.
    origin : (x, y)
        World position of the lower-left corner of ``passable``.
    grid_size : float
        Lattice spacing in metres; points lie at whole multiples of it in world coordinates.
    agent_radius : float
        A point is a position when the disc of this radius around it is passable.

    Returns
    -------
    Lattice
        The points of the largest set of positions joined by lattice steps (a step
        joins two 4-neighbours when the point halfway between them is a position
        too), as AI2-THOR reaches them from a start inside that set.
    """
    height, width = passable.shape
    # distance of each pixel centre to the nearest impassable pixel's edge, in metres
    padded = np.pad(passable.astype(np.uint8), 1)
    clearance = (cv2.distanceTransform(padded, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)[1:-1, 1:-1] - 0.5) * resolution
    x_low, y_low = origin
    k0 = int(np.ceil(x_low / grid_size))
    l0 = int(np.ceil(y_low / grid_size))
    columns = int(np.floor((x_low + width * resolution) / grid_size)) - k0 + 1
    rows = int(np.floor((y_low + height * resolution) / grid_size)) - l0 + 1
    if columns < 1 or rows < 1:
        return Lattice(np.zeros((max(rows, 0), max(columns, 0)), bool), k0, l0, grid_size)
    # positions and the midpoints between neighbours, on a lattice of half the spacing
    xs = (2 * k0 + np.arange(2 * columns - 1)) * grid_size / 2
    ys = (2 * l0 + np.arange(2 * rows - 1)) * grid_size / 2
    cols_px = np.floor((xs - x_low) / resolution).astype(int)
    rows_px = np.floor(height - (ys - y_low) / resolution).astype(int)
    inside_c = (cols_px >= 0) & (cols_px < width)
    inside_r = (rows_px >= 0) & (rows_px < height)
    sampled = clearance[np.ix_(np.clip(rows_px, 0, height - 1), np.clip(cols_px, 0, width - 1))]
    fine = (sampled >= agent_radius) & inside_r[:, None] & inside_c[None, :]
    fine[1::2, 1::2] = False  # the centre of four points is no step
    count, components = cv2.connectedComponents(fine.astype(np.uint8), connectivity=4)
    points = components[::2, ::2]
    if count <= 1:
        return Lattice(np.zeros_like(points, bool), k0, l0, grid_size)
    sizes = np.bincount(points.ravel(), minlength=count)
    sizes[0] = 0
    return Lattice(points == int(np.argmax(sizes)), k0, l0, grid_size)


def lattice_cells(lattice: Lattice, shape: tuple[int, int], resolution: float,
                  origin: tuple[float, float]) -> np.ndarray:
    """Draw each reachable point as the square cell of one lattice spacing around it.

    Parameters
    ----------
    lattice : Lattice
    shape : (H, W) of the map to draw
    resolution : metres per pixel of that map
    origin : world (x, y) of its lower-left corner

    Returns
    -------
    (H, W) bool: pixels whose centre is nearest to a reachable point.
    """
    height, width = shape
    x_centres = origin[0] + (np.arange(width) + 0.5) * resolution
    y_centres = origin[1] + (height - np.arange(height) - 0.5) * resolution
    # half-open cells [p - spacing / 2, p + spacing / 2): pixel centres on a cell edge go to the upper cell
    cols = np.floor(x_centres / lattice.spacing + 0.5).astype(int) - lattice.k0
    rows = np.floor(y_centres / lattice.spacing + 0.5).astype(int) - lattice.l0
    lattice_rows, lattice_cols = lattice.reachable.shape
    ok_c = (cols >= 0) & (cols < lattice_cols)
    ok_r = (rows >= 0) & (rows < lattice_rows)
    if not ok_c.any() or not ok_r.any():
        return np.zeros(shape, bool)
    cells = lattice.reachable[np.ix_(np.clip(rows, 0, lattice_rows - 1), np.clip(cols, 0, lattice_cols - 1))]
    return cells & ok_r[:, None] & ok_c[None, :]


class MapRasterParams(BaseModel):
    """Recipe params choosing how an environment draws its map (shared by the home simulator and ProcTHOR)."""

    model_config = ConfigDict(extra="forbid")
    raster: Literal["fine", "reachable"] = Field(
        default="fine", description="fine: floor, walls and furniture at the map's resolution; reachable: the cells "
        "of AI2-THOR-like reachable positions on a grid_size lattice, no walls drawn")
    grid_size: float = Field(default=GRID_SIZE_M, gt=0, description="lattice spacing of raster: reachable (metres)")
    agent_radius: float = Field(default=AGENT_RADIUS_M, ge=0,
                                description="agent radius of raster: reachable (metres)")
    furniture_in_map: bool = Field(default=True, description="furniture blocks the map (false: the map of the "
                                   "empty home, objects still in the scene)")

    def reachable_grid(self) -> ReachableGrid | None:
        """The :class:`ReachableGrid` of ``raster: reachable``, or None for the fine map."""
        return ReachableGrid(self.grid_size, self.agent_radius) if self.raster == "reachable" else None
