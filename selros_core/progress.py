"""A progress bar on a terminal, silence when piped."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Counts finished items and, on a TTY, redraws one status line with throughput."""

    def __init__(self, total: int, label: str = "", stream: TextIO | None = None, enabled: bool | None = None) -> None:
        self.total = total
        self.label = label
        self.done = 0
        self.failed = 0
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.started = time.perf_counter()

    def advance(self, note: str = "", failed: bool = False) -> None:
        self.done += 1
        self.failed += int(failed)
        if not self.enabled:
            return
        elapsed = max(time.perf_counter() - self.started, 1e-9)
        width = 28
        filled = int(width * self.done / max(self.total, 1))
        bar = "#" * filled + "-" * (width - filled)
        failures = f", {self.failed} failed" if self.failed else ""
        self.stream.write(f"\r{self.label} [{bar}] {self.done}/{self.total} "
                          f"{self.done / elapsed:.1f}/s{failures} {note[:30]:<30}")
        if self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()
