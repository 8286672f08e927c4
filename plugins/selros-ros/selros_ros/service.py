"""What the ROS 2 node and the rosbridge client share: a recipe served on every new map."""

from __future__ import annotations

import logging
import os
import threading
import time
from typing import Any, Callable

from selros_core import Scene
from selros_core.pipeline import Pipeline
from selros_core.recipe import load_recipe

from .messages import grid_from_message, result_messages
from .scheduler import LatestRunner

log = logging.getLogger("selros.ros")

Publish = Callable[[dict[str, dict[str, Any]]], None]


class MapService:
    """Segments and names the rooms of each new map and hands the result messages to ``publish``.

    Parameters
    ----------
    recipe : path of a recipe; its ``input:`` is ignored (the maps come from the topic). Every
        stage is validated now, so a bad recipe fails before the first map.
    publish : called with the result messages (keys of ``Topics.outputs``) after each run
    debounce_s : seconds a map must stay the latest before it is segmented
    frame_id : frame of the published results; empty: the map's own frame
    """

    def __init__(self, recipe: str | os.PathLike, publish: Publish, debounce_s: float = 1.0,
                 frame_id: str = "") -> None:
        self.recipe = load_recipe(recipe)
        self.pipeline = Pipeline.from_recipe(self.recipe)
        self.publish = publish
        self.frame_id = frame_id
        self.latest: dict[str, dict[str, Any]] | None = None
        self._latest_lock = threading.Lock()
        self.runner = LatestRunner(self._run, debounce_s)

    def on_map(self, message: Any) -> None:
        """Subscriber callback: cheap, the conversion and the run happen in the runner's thread."""
        self.runner.submit(message)

    def trigger(self) -> tuple[bool, str]:
        """The trigger service: (success, message)."""
        if self.runner.trigger():
            return True, "segmenting the latest map"
        return False, "no map received yet"

    def _run(self, message: Any) -> None:
        started = time.perf_counter()
        occupancy, frame = grid_from_message(message, "map message")
        if self.frame_id:
            frame["frame_id"] = self.frame_id
        result = self.pipeline.run(Scene(id=f"map-{frame['stamp']['sec']}", map=occupancy, meta={"ros": frame}))
        messages = result_messages(result, frame)
        with self._latest_lock:
            self.latest = messages
        self.publish(messages)
        log.info("map %d x %d: %d rooms published in %.2f s", occupancy.shape[1], occupancy.shape[0],
                 len(result.improved.rooms), time.perf_counter() - started)

    def republish(self) -> None:
        """Publish the last results again (after a reconnection)."""
        with self._latest_lock:
            latest = self.latest
        if latest is not None:
            try:
                self.publish(latest)
            except Exception as error:
                log.error("could not republish the results: %s", error)

    def close(self) -> None:
        self.runner.close()

