"""Progress of long commands: a tqdm bar (count, rate, ETA) on a terminal, plain periodic lines in logs.

    with Progress(total=30, desc="neat/os 3v2 seed 0", unit="gen") as progress:
        evolve(spec, progress=progress, reporter=lambda done, row: progress.update_to(done))

:class:`Progress` is also a file-like stream for the command's own messages: on a terminal they are
printed above the bar (``tqdm.write``), elsewhere passed through unchanged. Whether the stream is a
terminal decides (``tty=None``); off a terminal a status line is printed at most every ``interval``
seconds and once at the end, so logs stay short.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _clock(seconds: float) -> str:
    seconds = int(round(max(seconds, 0.0)))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Progress:
    """Progress towards ``total`` units of work (``update_to`` the number done)."""

    def __init__(self, total: int, desc: str, unit: str = "it", stream: TextIO | None = None,
                 interval: float = 30.0, tty: bool | None = None, enabled: bool = True) -> None:
        self.total, self.desc, self.unit = int(total), desc, unit
        self.stream = stream if stream is not None else sys.stderr
        self.interval = interval
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)()) if tty is None else tty
        self.done = 0
        self._start = time.monotonic()
        # rates count from the first update on, so work done before it (a resumed run's earlier
        # generations, numba's compilation) does not distort the ETA
        self._first: tuple[float, int] | None = None
        self._last_line = self._start
        self._bar = None
        if self.enabled and self.tty:
            from tqdm import tqdm

            self._bar = tqdm(total=self.total, desc=desc, unit=unit, file=self.stream, dynamic_ncols=True,
                             leave=True)

    # ---- progress ----

    def update_to(self, done: int, **postfix) -> None:
        """``done`` units are finished; ``postfix`` values (e.g. ``max="5.2 s"``) are shown beside."""
        if not self.enabled:
            return
        now = time.monotonic()
        self.done = int(done)
        if self._bar is not None:
            if postfix:
                self._bar.set_postfix(postfix, refresh=False)
            self._bar.update(self.done - self._bar.n)
        elif now - self._last_line >= self.interval or self.done >= self.total:
            self._last_line = now
            self.stream.write(self.status_line(now, postfix) + "\n")
            self.stream.flush()
        if self._first is None:
            self._first = (now, self.done)

    def status_line(self, now: float | None = None, postfix: dict | None = None) -> str:
        """``desc: done/total unit (p%), rate unit/s, elapsed H:MM:SS, ETA H:MM:SS[, key value ...]``."""
        now = time.monotonic() if now is None else now
        elapsed = now - self._start
        t0, d0 = self._first if self._first is not None and self.done > self._first[1] else (self._start, 0)
        rate = (self.done - d0) / (now - t0) if now > t0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        pct = 100.0 * self.done / self.total if self.total else 100.0
        eta = _clock(left) if left == left else "?"
        extra = "".join(f", {k} {v}" for k, v in (postfix or {}).items())
        return (f"{self.desc}: {self.done}/{self.total} {self.unit} ({pct:.0f}%), {rate:.3g} {self.unit}/s, "
                f"elapsed {_clock(elapsed)}, ETA {eta}{extra}")

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ---- a stream for messages ----

    def write(self, text: str) -> int:
        if self._bar is not None:
            if text.strip():
                self._bar.write(text.rstrip("\n"), file=self.stream)
        else:
            self.stream.write(text)
        return len(text)

    def flush(self) -> None:
        self.stream.flush()

    def isatty(self) -> bool:
        return self.tty
