"""Where a process keeps the files it writes for itself (FMUs it extracts, files shipped to
it, the native master's work files): in a dask worker, the worker's own directory, which dask
removes with the worker (and, for a worker that died, when the next worker starts in the same
base directory); elsewhere one temporary directory per process, removed when the process ends
(forked pool workers included, which end without running `atexit`). Before, these files went
to the system's temporary directory and outlived the workers (one 32 MB copy of the FMUs per
build and worker, never removed)."""

from __future__ import annotations

import multiprocessing.util
import os
import shutil
import sys
import tempfile
import threading
from pathlib import Path

_OWN: dict[int, Path] = {}  # by process id: a forked child makes its own
_LOCK = threading.Lock()


def _worker_directory() -> Path | None:
    if "distributed" not in sys.modules:  # not imported: this process runs no worker
        return None
    from distributed import get_worker

    try:
        return Path(get_worker().local_directory)
    except ValueError:  # not in a worker
        return None


def directory() -> Path:
    """This process's scratch directory (see the module's docstring)."""
    worker = _worker_directory()
    if worker is not None:
        return worker
    pid = os.getpid()
    with _LOCK:
        if pid not in _OWN:
            own = Path(tempfile.mkdtemp(prefix="mrseat-"))
            # Runs at interpreter exit and at the end of a multiprocessing child.
            multiprocessing.util.Finalize(
                None, shutil.rmtree, (own, True), exitpriority=0
            )
            _OWN[pid] = own
        return _OWN[pid]
