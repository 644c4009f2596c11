"""Where a process keeps the files it writes for itself (FMUs it extracts, files shipped to
it): in a dask worker, the worker's own directory, which dask removes with the worker (and
purges for workers that died); elsewhere one temporary directory per process, removed at exit.
Before, they went to the system's temporary directory and outlived the workers (one 32 MB copy
of the FMUs per build and worker, never removed)."""

from __future__ import annotations

import atexit
import shutil
import tempfile
import threading
from pathlib import Path

_OWN: list[Path] = []
_LOCK = threading.Lock()


def _worker_directory() -> Path | None:
    try:
        from distributed import get_worker
    except ImportError:
        return None
    try:
        return Path(get_worker().local_directory)
    except ValueError:  # not in a worker
        return None


def directory() -> Path:
    """This process's scratch directory (see the module's docstring)."""
    worker = _worker_directory()
    if worker is not None:
        return worker
    with _LOCK:
        if not _OWN:
            _OWN.append(Path(tempfile.mkdtemp(prefix="mrseat-")))
            atexit.register(shutil.rmtree, _OWN[0], True)
        return _OWN[0]
