"""Progress of a long stage: a `tqdm` bar with the time left on a terminal; one line when the
stage ends otherwise (CI logs stay readable). A stage whose runs differ in cost gives each run's
expected work, so that the time left follows the work done rather than the count; a stage that
runs them on several workers also gives the seconds each took, so that the time the unfinished
runs have already had counts as done."""

from __future__ import annotations

import sys
import time
from typing import Self

from tqdm import tqdm


def duration(seconds: float) -> str:
    """``seconds`` as a person reads a time left: ``45 s``, ``12 min``, ``1 h 05 min``."""
    s = round(seconds)
    if s < 90:
        return f"{s} s"
    m = round(s / 60)
    return f"{m} min" if m < 60 else f"{m // 60} h {m % 60:02d} min"


class Bar:
    """``with Bar("sweep", total, "runs") as bar: … bar.update(n); bar.write(line)``.

    ``work``: the expected cost of each of the ``total`` items (any unit); each `update` then
    names the work it completes. Without ``workers``, the time left is the elapsed time scaled
    by the work still to do over the work done. With ``workers`` (items run that many at a
    time), each `update` also gives the seconds its items took (``busy``): the time left is the
    seconds per unit of work so far times the work left, less the time the running items have
    had (the workers' time not spent on ended ones), shared by the workers."""

    def __init__(
        self,
        stage: str,
        total: int,
        unit: str,
        work: list[float] | None = None,
        workers: int | None = None,
    ) -> None:
        if work is not None and (len(work) != total or not all(w > 0 for w in work)):
            raise ValueError(f"{stage}: work needs {total} positive costs, got {work}")
        if workers is not None and workers < 1:
            raise ValueError(f"{stage}: workers must be >= 1, got {workers}")
        self.stage, self.total, self.unit = stage, total, unit
        self.work_total = float(sum(work)) if work is not None else float(total)
        self.weighted = work is not None
        self.workers = workers
        # Our own time left in the bar's postfix: tqdm's follows the count or the work alone.
        self.own_estimate = self.weighted or workers is not None
        self.done = 0
        self.work_done = 0.0
        self.busy_done = 0.0
        self.terminal = sys.stderr.isatty()
        self._bar = None

    def __enter__(self) -> Self:
        self.start = time.perf_counter()
        if self.terminal:
            if self.own_estimate:
                self._bar = tqdm(
                    total=self.work_total,
                    desc=self.stage,
                    bar_format="{desc}: {percentage:3.0f}%|{bar}| {postfix} [{elapsed}]",
                )
                self._bar.set_postfix_str(self._status())
            else:
                self._bar = tqdm(
                    total=self.total, desc=self.stage, unit=f" {self.unit}"
                )
        return self

    def update(
        self, n: int = 1, work: float | None = None, busy: float | None = None
    ) -> None:
        """``n`` items ended; ``work``: their cost (required when the bar has ``work``);
        ``busy``: the seconds they took (required when the bar has ``workers``)."""
        if self.weighted and work is None:
            raise ValueError(
                f"{self.stage}: an update of a weighted bar names its work"
            )
        if self.workers is not None and busy is None:
            raise ValueError(f"{self.stage}: an update on workers names its seconds")
        w = float(n) if work is None else float(work)
        self.done += n
        self.work_done += w
        self.busy_done += busy or 0.0
        if self._bar is not None:
            if self.own_estimate:
                self._bar.set_postfix_str(self._status(), refresh=False)
            self._bar.update(w)

    def left(self) -> float | None:
        """Seconds left by the work done so far (None before any)."""
        if self.work_done <= 0.0:
            return None
        elapsed = time.perf_counter() - self.start
        to_do = max(self.work_total - self.work_done, 0.0)
        if self.workers is None:
            return elapsed * to_do / self.work_done
        running = max(self.workers * elapsed - self.busy_done, 0.0)
        per_work = self.busy_done / self.work_done
        return max(per_work * to_do - running, 0.0) / self.workers

    def _status(self) -> str:
        """``k/n runs, ~T left`` (no time left before the first item ends or after the last)."""
        status = f"{self.done}/{self.total} {self.unit}"
        left = self.left()
        if left is not None and self.done < self.total:
            status += f", ~{duration(left)} left"
        return status

    def write(self, line: str) -> None:
        """A line above the bar; without a terminal, with the count and the time left."""
        if self._bar is not None:
            self._bar.write(line)
            return
        if self.done < self.total and self.left() is not None:
            line += f"  [{self._status()}]"
        print(line, flush=True)

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.close()
        print(
            f"{self.stage}: {self.done} of {self.total} {self.unit} in "
            f"{time.perf_counter() - self.start:.1f} s",
            flush=True,
        )
