"""The latest-map runner: debounced, one run at a time, the latest map wins, failures logged."""

import threading
import time

import pytest

from selros_core import SelrosError
from selros_ros.scheduler import LatestRunner


class Recorder:
    """A job that records what it ran on, how many ran at once, and can be held mid-run."""

    def __init__(self, hold: bool = False) -> None:
        self.ran: list = []
        self.active = 0
        self.most_active = 0
        self.started = threading.Event()
        self.release = threading.Event()
        if not hold:
            self.release.set()
        self.lock = threading.Lock()

    def __call__(self, item) -> None:
        with self.lock:
            self.active += 1
            self.most_active = max(self.most_active, self.active)
        self.started.set()
        self.release.wait(10)
        time.sleep(0.01)
        with self.lock:
            self.active -= 1
        if item == "bad":
            raise SelrosError("bad map")
        if item == "bug":
            raise RuntimeError("a bug")
        self.ran.append(item)


def test_a_burst_of_maps_runs_once_on_the_latest():
    job = Recorder()
    runner = LatestRunner(job, debounce_s=0.2)
    for n in range(5):
        runner.submit(n)
        time.sleep(0.02)
    assert job.ran == []  # still settling
    assert runner.wait_idle(5)
    assert job.ran == [4]
    runner.close()


def test_maps_during_a_run_wait_and_only_the_newest_runs_next():
    job = Recorder(hold=True)
    runner = LatestRunner(job, debounce_s=0.0)
    runner.submit("first")
    assert job.started.wait(5)
    for item in ("second", "third", "fourth"):
        runner.submit(item)
    job.release.set()
    assert runner.wait_idle(5)
    assert job.ran == ["first", "fourth"] and job.most_active == 1
    runner.close()


def test_failures_are_logged_and_the_runner_keeps_serving(caplog):
    job = Recorder()
    runner = LatestRunner(job, debounce_s=0.0)
    for item in ("bad", "bug", "good"):
        runner.submit(item)
        assert runner.wait_idle(5)
    assert job.ran == ["good"] and runner.failures == 2 and runner.runs == 1
    assert "map not segmented: bad map" in caplog.text and "a bug" in caplog.text
    runner.close()


def test_trigger_runs_the_latest_map_again_at_once():
    job = Recorder()
    runner = LatestRunner(job, debounce_s=30.0)
    assert not runner.trigger()  # nothing yet
    runner.submit("map")
    assert runner.trigger()  # no 30 s wait
    assert runner.wait_idle(5) and job.ran == ["map"]
    assert runner.trigger() and runner.wait_idle(5)
    assert job.ran == ["map", "map"]
    runner.close()


def test_negative_debounce_is_refused():
    with pytest.raises(SelrosError, match="debounce must be zero or more seconds"):
        LatestRunner(lambda item: None, debounce_s=-1)
