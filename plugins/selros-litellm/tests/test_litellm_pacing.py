"""Backoff, Retry-After parsing and the requests-per-minute pacer."""

from __future__ import annotations

import threading
import time
from datetime import datetime, timezone

import pytest

from selros_litellm.pacing import RequestPacer, backoff_delay, parse_retry_after


def test_backoff_doubles_after_each_failure_up_to_the_cap():
    assert [backoff_delay(n, 0.5, 3.0) for n in range(1, 6)] == [0.5, 1.0, 2.0, 3.0, 3.0]


@pytest.mark.parametrize(("header", "expected"), [
    ("2", 2.0), ("0.25", 0.25), ("-4", 0.0), (None, None), ("  ", None), ("soon", None),
    ("Sun, 13 Dec 2026 08:00:30 GMT", 30.0),   # an HTTP date half a minute after `now`
    ("Sun, 13 Dec 2026 07:59:00 GMT", 0.0),    # a date already past
])
def test_retry_after_reads_seconds_and_http_dates(header, expected):
    now = datetime(2026, 12, 13, 8, 0, 0, tzinfo=timezone.utc)
    assert parse_retry_after(header, now=now) == expected


def test_pacer_spaces_concurrent_callers_evenly():
    pacer = RequestPacer(requests_per_minute=600)  # one start every 0.1 s
    starts: list[float] = []
    lock = threading.Lock()

    def call() -> None:
        pacer.wait()
        with lock:
            starts.append(time.monotonic())

    threads = [threading.Thread(target=call) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()

    starts.sort()
    assert all(later - earlier >= 0.095 for earlier, later in zip(starts, starts[1:]))


def test_pacer_without_a_limit_never_waits(monkeypatch):
    sleeps = []
    monkeypatch.setattr(time, "sleep", sleeps.append)
    for _ in range(100):
        RequestPacer(requests_per_minute=None).wait()
    assert sleeps == []
    limited = RequestPacer(requests_per_minute=60)
    for _ in range(3):
        limited.wait()
    assert sleeps == pytest.approx([1.0, 2.0], abs=0.1)  # the same hook sees a limit's waits (no time passes)
