"""Progress of a long stage: a `tqdm` bar with the time left on a terminal; one line when the
stage ends otherwise (CI logs stay readable)."""

from __future__ import annotations

import sys
import time
from typing import Self

from tqdm import tqdm


class Bar:
    """``with Bar("sweep", total, "runs") as bar: … bar.update(n); bar.write(line)``."""

    def __init__(self, stage: str, total: int, unit: str) -> None:
        self.stage, self.total, self.unit = stage, total, unit
        self.done = 0
        self.terminal = sys.stderr.isatty()
        self._bar = None

    def __enter__(self) -> Self:
        self.start = time.perf_counter()
        if self.terminal:
            self._bar = tqdm(total=self.total, desc=self.stage, unit=f" {self.unit}")
        return self

    def update(self, n: int = 1) -> None:
        self.done += n
        if self._bar is not None:
            self._bar.update(n)

    def write(self, line: str) -> None:
        if self._bar is not None:
            self._bar.write(line)
        else:
            print(line, flush=True)

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.close()
        print(
            f"{self.stage}: {self.done} of {self.total} {self.unit} in "
            f"{time.perf_counter() - self.start:.1f} s",
            flush=True,
        )
