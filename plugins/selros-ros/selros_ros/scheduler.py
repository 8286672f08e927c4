"""Maps arrive faster than the pipeline runs: debounce them, run one at a time, the latest map wins."""

from __future__ import annotations

import logging
import threading
import time
from typing import Any, Callable

from selros_core import SelrosError

log = logging.getLogger("selros.ros")


class LatestRunner:
    """Runs ``job`` on the latest submitted item in a worker thread.

    A run starts ``debounce_s`` after the last submission (a SLAM map that updates every
    second is segmented once it settles), never two at a time; items submitted during a
    run replace each other and the newest runs next. A job that raises is logged and the
    runner keeps serving.
    """

    def __init__(self, job: Callable[[Any], None], debounce_s: float = 1.0) -> None:
        if debounce_s < 0:
            raise SelrosError(f"debounce must be zero or more seconds, got {debounce_s}")
        self._job = job
        self._debounce_s = debounce_s
        self._condition = threading.Condition()
        self._latest: Any = None
        self._submitted = 0  # generation of the latest item
        self._started = 0  # generation of the item last taken for a run
        self._due = 0.0
        self._now = False
        self._running = False
        self._closed = False
        self.runs = 0
        self.failures = 0
        self._thread = threading.Thread(target=self._serve, name="selros-runner", daemon=True)
        self._thread.start()

    def submit(self, item: Any) -> None:
        """Make ``item`` the latest; it runs after the debounce unless a newer one arrives first."""
        with self._condition:
            self._latest = item
            self._submitted += 1
            self._due = time.monotonic() + self._debounce_s
            self._condition.notify_all()

    def trigger(self) -> bool:
        """Run on the latest item now (after the current run, if any); False when nothing was submitted yet."""
        with self._condition:
            if self._latest is None:
                return False
            if self._started == self._submitted:
                self._submitted += 1  # run the same item again
            self._now = True
            self._condition.notify_all()
            return True

    def wait_idle(self, timeout: float) -> bool:
        """Wait until every submitted item has run (or was replaced); False on timeout."""
        deadline = time.monotonic() + timeout
        with self._condition:
            while self._running or self._started != self._submitted:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._condition.wait(remaining)
            return True

    def close(self) -> None:
        with self._condition:
            self._closed = True
            self._condition.notify_all()
        self._thread.join(timeout=30)

    def _next(self) -> Any:
        with self._condition:
            while not self._closed:
                if self._started != self._submitted:
                    wait = 0.0 if self._now else self._due - time.monotonic()
                    if wait <= 0:
                        self._started, self._now, self._running = self._submitted, False, True
                        return self._latest
                    self._condition.wait(wait)
                else:
                    self._condition.wait()
            return None

    def _serve(self) -> None:
        while True:
            item = self._next()
            if item is None:
                return
            try:
                self._job(item)
                self.runs += 1
            except SelrosError as error:
                self.failures += 1
                log.error("map not segmented: %s", error)
            except Exception:  # a bug or a broken plugin must not stop the node
                self.failures += 1
                log.exception("map not segmented: the run failed")
            finally:
                with self._condition:
                    self._running = False
                    self._condition.notify_all()
