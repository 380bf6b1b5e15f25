"""A one-line progress bar with rate, ETA and failure count, for long benchmark runs.

On a terminal the line is redrawn in place; into a file or pipe it prints a line every
``every_s`` seconds (so CI logs stay short).
"""
from __future__ import annotations

import sys
import time

WIDTH = 30


def _clock(seconds: float) -> str:
    seconds = int(max(seconds, 0))
    h, rem = divmod(seconds, 3600)
    return f"{h}:{rem // 60:02d}:{rem % 60:02d}" if h else f"{rem // 60:02d}:{rem % 60:02d}"


class ProgressBar:
    def __init__(self, total: int, stream=sys.stderr, every_s: float = 30.0):
        self.total, self.stream, self.every_s = max(int(total), 1), stream, every_s
        self.done = self.failed = 0
        self.t0 = self._last = time.monotonic()
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def line(self) -> str:
        elapsed = time.monotonic() - self.t0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        fill = int(WIDTH * self.done / self.total)
        eta_text = _clock(eta) if eta == eta else "--:--"
        return (f"[{'#' * fill}{'.' * (WIDTH - fill)}] {self.done}/{self.total} "
                f"{rate:.2f} plans/s elapsed {_clock(elapsed)} ETA {eta_text} "
                f"failed {self.failed}")

    def update(self, row: dict):
        """Count one finished row (``status`` other than ok counts as failed)."""
        self.done += 1
        self.failed += row.get("status") != "ok"
        now = time.monotonic()
        if self.tty:
            self.stream.write("\r" + self.line())
            self.stream.flush()
        elif now - self._last >= self.every_s or self.done == self.total:
            self._last = now
            print(self.line(), file=self.stream, flush=True)

    def close(self):
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
