"""When to send the next request: exponential backoff, Retry-After, a requests-per-minute limit."""

from __future__ import annotations

import email.utils
import threading
import time
from datetime import datetime, timezone


def backoff_delay(failures: int, backoff_s: float, max_backoff_s: float) -> float:
    """Seconds to wait after the ``failures``-th consecutive failure (1, 2, ...).

    Parameters
    ----------
    failures : int
        How many attempts have failed so far (at least 1).
    backoff_s : float
        Wait after the first failure; each further failure doubles it.
    max_backoff_s : float
        Upper bound of any wait.

    Returns
    -------
    float
        ``min(backoff_s * 2 ** (failures - 1), max_backoff_s)``.
    """
    return min(backoff_s * 2.0 ** (failures - 1), max_backoff_s)


def parse_retry_after(value: str | None, now: datetime | None = None) -> float | None:
    """Seconds a ``Retry-After`` header asks to wait, or None when absent or unreadable.

    Parameters
    ----------
    value : str or None
        The header: a number of seconds (``"2"``, ``"0.5"``) or an HTTP date.
    now : datetime, optional
        The current time (UTC) for an HTTP date; defaults to the clock.

    Returns
    -------
    float or None
        The wait in seconds (never negative), None when the header says nothing usable.
    """
    if value is None or not value.strip():
        return None
    text = value.strip()
    try:
        return max(0.0, float(text))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(text)
    except (TypeError, ValueError):
        return None
    if when.tzinfo is None:
        when = when.replace(tzinfo=timezone.utc)
    current = now if now is not None else datetime.now(timezone.utc)
    return max(0.0, (when - current).total_seconds())


class RequestPacer:
    """Spaces request starts evenly so that at most ``requests_per_minute`` start per minute.

    Thread-safe: every caller of :meth:`wait` gets its own slot, ``60 / requests_per_minute``
    seconds after the previous one. ``None`` means no limit.
    """

    def __init__(self, requests_per_minute: float | None) -> None:
        self.interval_s = 60.0 / requests_per_minute if requests_per_minute else 0.0
        self._next_slot = 0.0
        self._lock = threading.Lock()

    def wait(self) -> None:
        """Block until this caller's slot has come."""
        if self.interval_s == 0.0:
            return
        with self._lock:
            now = time.monotonic()
            slot = max(now, self._next_slot)
            self._next_slot = slot + self.interval_s
        if slot > now:
            time.sleep(slot - now)
