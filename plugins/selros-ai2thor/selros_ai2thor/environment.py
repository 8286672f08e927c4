"""The ``ai2thor`` environment: a ProcTHOR house (or a built-in scene) in a running AI2-THOR controller."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator
from selros_core import Environment, GroundTruth, OccupancyMap, Scene, SelrosError
from selros_environments.procthor import house_to_scene, iter_houses

from .geometry import occupancy_from_reachable, orthographic_extent, reachable_array, resample_labels
from .metadata import world_objects_from_metadata
from .observer import ThorObserver

PLATFORMS = ("CloudRendering", "Linux64", "OSXIntel64")


class AI2ThorEnvironment(Environment):
    """A house rendered by a real AI2-THOR Unity build; views are teleports of the agent."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")

        house: str | None = Field(None, description="ProcTHOR house: a .json file, or a .jsonl / .jsonl.gz file "
                                                    "with one house per line (see house_index)")
        house_index: int = Field(0, ge=0, description="line of a .jsonl / .jsonl.gz house file to load")
        scene_name: str | None = Field(None, description="a scene built into the Unity build (e.g. FloorPlan1) "
                                                         "instead of a house file")
        scene_id: str | None = Field(None, description="id of the scene in outputs (default: the ProcTHOR "
                                                       "reader's house id, i.e. the file's stem, or stem-index for "
                                                       "JSONL; or scene_name)")
        local_executable_path: str | None = Field(None, description="path of the AI2-THOR Unity executable")
        commit_id: str | None = Field(None, description="AI2-THOR build commit id (with allow_download, the build "
                                                        "ai2thor fetches; default: the one ai2thor pins)")
        platform: Literal["CloudRendering", "Linux64", "OSXIntel64"] | None = Field(
            None, description="rendering platform: CloudRendering (headless, Vulkan GPU), Linux64 (needs an X "
                              "display), OSXIntel64; default: ai2thor's choice for this machine")
        allow_download: bool = Field(False, description="let ai2thor download the Unity build when "
                                                        "local_executable_path is not set")
        x_display: str | None = Field(None, description="X display for the Linux64 platform, e.g. ':0'")
        gpu_device: int | None = Field(None, description="GPU index for CloudRendering")
        width: int = Field(600, gt=0, description="frame width in pixels")
        height: int = Field(600, gt=0, description="frame height in pixels")
        field_of_view: float = Field(90.0, gt=0, lt=180, description="camera horizontal field of view, degrees")
        grid_size: float = Field(0.25, gt=0, description="metres between reachable positions (AI2-THOR gridSize)")
        visibility_distance: float = Field(5.0, gt=0, description="metres within which AI2-THOR flags objects "
                                                                  "visible (room scale from a room's centre)")
        horizon: float = Field(0.0, ge=-30, le=60, description="camera pitch in degrees for every view, positive "
                                                               "looking down")
        render_instance_segmentation: bool = Field(True, description="render instance masks with each view (object "
                                                                     "boxes for the ai2thor-metadata detector)")
        server_timeout: float = Field(100.0, gt=0, description="seconds to wait for one simulator step")
        map_source: Literal["reachable", "house"] = Field(
            "reachable", description="reachable: 2D map from GetReachablePositions (the paper's); house: the "
                                     "ProcTHOR reader's map of the house file (walls, doors, furniture)")
        resolution: float = Field(0.05, gt=0, description="metres per map pixel")
        free_margin: float = Field(0.0, ge=0, description="metres each reachable cell is grown by (e.g. the agent "
                                                          "radius) in the reachable map")
        ground_truth: bool = Field(True, description="room ground truth from the house file via the ProcTHOR "
                                                     "reader (houses only)")
        top_view: bool = Field(True, description="render an orthographic top-down image into scene.meta['top_view']")

        @model_validator(mode="after")
        def _one_source(self) -> "AI2ThorEnvironment.Params":
            if (self.house is None) == (self.scene_name is None):
                raise ValueError("set exactly one of house (a ProcTHOR house file) or scene_name (a built-in scene)")
            if self.map_source == "house" and self.house is None:
                raise ValueError("map_source 'house' needs a house file; use map_source: reachable with scene_name")
            return self

    def load(self) -> Scene:
        house_id, house = read_house(Path(self.params.house), self.params.house_index) if self.params.house \
            else (str(self.params.scene_name), None)
        controller = start_controller(self.params, house)
        try:
            return scene_from_controller(controller, self.params, house, self.params.scene_id or house_id)
        except BaseException:
            controller.stop()
            raise


def read_house(path: Path, index: int = 0) -> tuple[str, dict]:
    """The id and dict of house ``index`` of a ProcTHOR .json / .jsonl / .jsonl.gz file (the ProcTHOR reader's ids)."""
    count = 0
    for house_id, house in iter_houses(path):
        if count == index:
            if not isinstance(house, dict) or "rooms" not in house:
                raise SelrosError(f"house {house_id} in {path} is not a ProcTHOR house: it has no 'rooms' list")
            return house_id, house
        count += 1
    raise SelrosError(f"house file {path} has {count} house(s); house_index {index} is not among 0 to {count - 1}")


def controller_arguments(params: AI2ThorEnvironment.Params, house: dict | None) -> dict[str, Any]:
    """Keyword arguments of ``ai2thor.controller.Controller`` for these parameters.

    Raises a :class:`SelrosError` before anything starts when no Unity build is
    available without a download the user did not allow.
    """
    arguments: dict[str, Any] = {
        "agentMode": "default",
        "scene": house if house is not None else params.scene_name,
        "width": params.width,
        "height": params.height,
        "fieldOfView": params.field_of_view,
        "gridSize": params.grid_size,
        "snapToGrid": True,
        "rotateStepDegrees": 90,
        "visibilityDistance": params.visibility_distance,
        "renderInstanceSegmentation": params.render_instance_segmentation,
        "server_timeout": params.server_timeout,
    }
    if params.local_executable_path is not None:
        executable = Path(params.local_executable_path).expanduser()
        if not executable.is_file():
            raise SelrosError(f"local_executable_path {executable} is not a file; give the AI2-THOR Unity "
                              "executable (e.g. .../thor-Linux64-<commit>/thor-Linux64-<commit>)")
        arguments["local_executable_path"] = str(executable)
    elif not params.allow_download:
        build = f"build {params.commit_id}" if params.commit_id else "the build it pins"
        raise SelrosError("the ai2thor environment needs a Unity build: set local_executable_path to the AI2-THOR "
                          f"executable, or allow_download: true to let ai2thor download {build} (about 1 GB)")
    if params.commit_id is not None:
        arguments["commit_id"] = params.commit_id
    if params.platform is not None:
        import ai2thor.platform

        arguments["platform"] = getattr(ai2thor.platform, params.platform)
    if params.x_display is not None:
        arguments["x_display"] = params.x_display
    if params.gpu_device is not None:
        arguments["gpu_device"] = params.gpu_device
    return arguments


def start_controller(params: AI2ThorEnvironment.Params, house: dict | None) -> Any:
    """Start the AI2-THOR Unity process with the house (or scene) loaded."""
    arguments = controller_arguments(params, house)
    from ai2thor.controller import Controller

    try:
        return Controller(**arguments)
    except Exception as error:
        raise SelrosError(f"AI2-THOR failed to start ({type(error).__name__}: {error}); check "
                          "local_executable_path, platform (CloudRendering needs a Vulkan GPU, Linux64 an X display) "
                          "and that the house JSON matches the build's version") from error


def step_result(controller: Any, action: str, **arguments: Any) -> Any:
    """Run one controller action and return its event; a failed action is one clear error."""
    event = controller.step(action=action, **arguments)
    if not event.metadata.get("lastActionSuccess", False):
        raise SelrosError(f"AI2-THOR action {action} failed: {event.metadata.get('errorMessage') or 'no message'}")
    return event


def scene_from_controller(controller: Any, params: AI2ThorEnvironment.Params, house: dict | None,
                          scene_id: str) -> Scene:
    """Build the SeLRoS scene of the house loaded in a running controller.

    The map comes from ``GetReachablePositions`` (or the ProcTHOR reader), ground
    truth from the house file, world objects from the simulator's metadata, the
    top view from an orthographic third-party camera; ``render`` is a
    :class:`ThorObserver` on the controller.
    """
    reachable = reachable_array(step_result(controller, "GetReachablePositions").metadata["actionReturn"])
    skipped: list[str] = []
    ground_truth = None
    house_scene = house_to_scene(house, resolution=params.resolution, house_id=scene_id) if house is not None and (
        params.ground_truth or params.map_source == "house") else None
    reachable_map = occupancy_from_reachable(reachable[:, [0, 2]], params.grid_size, params.resolution,
                                             params.free_margin)
    occupancy: OccupancyMap = house_scene.map if params.map_source == "house" else reachable_map
    if house_scene is not None and params.ground_truth and house_scene.ground_truth is not None:
        truth = house_scene.ground_truth
        labels = truth.labels if occupancy is house_scene.map else resample_labels(truth.labels, house_scene.map,
                                                                                   occupancy)
        ground_truth = GroundTruth(labels=labels, types={k: v for k, v in truth.types.items() if (labels == k).any()})
        skipped.extend(house_scene.skipped)
    elif params.ground_truth and house is None:
        skipped.append(f"no room ground truth: built-in scene {params.scene_name} has no house file")
    objects = world_objects_from_metadata(controller.last_event.metadata.get("objects", []))
    meta: dict[str, Any] = {"source": "ai2thor", "grid_size": params.grid_size,
                            "reachable_positions": int(len(reachable))}
    if params.top_view:
        meta["top_view"] = top_view(controller)
    observer = ThorObserver(controller=controller, reachable=reachable, horizon=params.horizon)
    return Scene(id=scene_id, map=occupancy, ground_truth=ground_truth, world_objects=objects, render=observer,
                 skipped=skipped, meta=meta)


def top_view(controller: Any) -> dict[str, Any]:
    """An orthographic top-down image of the house and the world extent it covers.

    Returns ``{"image": (H, W, 3) uint8 RGB, "extent": (x_min, x_max, y_min, y_max)
    in map metres, "camera": the camera properties used}``; ``selros run`` writes the
    image as ``top_view.png`` with the run's other outputs.
    """
    camera = step_result(controller, "GetMapViewCameraProperties").metadata["actionReturn"]
    event = step_result(controller, "AddThirdPartyCamera", skyboxColor="white", **camera)
    if not event.third_party_camera_frames:
        raise SelrosError("AI2-THOR added the top-view camera but returned no frame for it")
    image = np.asarray(event.third_party_camera_frames[-1], dtype=np.uint8)
    extent = orthographic_extent(camera, image.shape[1], image.shape[0])
    return {"image": image, "extent": extent, "camera": camera}
