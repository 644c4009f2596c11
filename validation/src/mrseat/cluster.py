"""The dask plumbing every distributed command shares (`mrseat.sweep`,
`mrseat.table2_cluster`): a client on a `distributed.LocalCluster` or on a running scheduler,
the workers' version check, and files shipped to the workers as bytes (no shared file system
is assumed)."""

from __future__ import annotations

import hashlib
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import mrseat
from mrseat import scratch


@dataclass(frozen=True)
class ShippedFile:
    """A file's bytes as the client read them (an FMU, a program), shipped to the workers
    with each task."""

    name: str
    data: bytes

    @classmethod
    def read(cls, path: Path) -> ShippedFile:
        return cls(path.name, path.read_bytes())

    def local_path(self, executable: bool = False) -> Path:
        """The file in this process's file system: written once per content into its
        scratch directory (`mrseat.scratch`), then reused (``executable``: with its execute
        bits set)."""
        digest = hashlib.sha256(self.data).hexdigest()[:16]
        path = scratch.directory() / f"file-{digest}" / self.name
        if not path.is_file():
            path.parent.mkdir(exist_ok=True)
            # A partial file of its own: threads of one worker may write the same file at once.
            fd, name = tempfile.mkstemp(dir=path.parent, suffix=".part")
            partial = Path(name)
            with os.fdopen(fd, "wb") as f:
                f.write(self.data)
            partial.chmod(0o755 if executable else 0o644)
            partial.replace(path)
        return path


class VersionMismatchError(RuntimeError):
    """A worker without `mrseat` or with another version than the client's."""


def _worker_version() -> str | None:
    try:
        import mrseat as worker_mrseat
    except ImportError:
        return None
    return worker_mrseat.__version__


def check_workers(client) -> int:
    """Raise `VersionMismatchError` unless every worker imports `mrseat` at the client's
    version; the number of workers otherwise."""
    versions = client.run(_worker_version)
    wrong = {w: v for w, v in versions.items() if v != mrseat.__version__}
    if wrong:
        raise VersionMismatchError(
            f"the client runs mrseat {mrseat.__version__}, but worker(s) "
            + ", ".join(
                f"{w} {'lack mrseat' if v is None else f'run {v}'}"
                for w, v in sorted(wrong.items())
            )
            + " (install it there with `pip install ./validation`)"
        )
    return len(versions)


def client(scheduler: str | None, workers: int | None):
    """A `distributed.Client` on ``scheduler``, or on a new `LocalCluster` of ``workers``
    single-threaded worker processes (default: one per core); and that cluster (or None),
    for the caller to close."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        return Client(scheduler), None
    local = LocalCluster(
        n_workers=workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
    )
    return Client(local), local
