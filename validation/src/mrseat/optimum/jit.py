"""Options of CasADi's compiled functions, with the compiler's temporary files (C source, object,
library) in a scratch directory instead of the working directory: CasADi removes them in its
destructors, which a process pool's worker does not run when it ends, so the causal ceiling's
workers left dozens of them in the repository's root."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

ENV = "MRSEAT_JIT_DIR"  # the scratch directory, inherited by worker processes


def options(flags: str) -> dict:
    """``jit`` options of a `casadi.Function` compiled with ``flags`` (e.g. ``-O2``)."""
    directory = os.environ.get(ENV) or tempfile.gettempdir()
    return {
        "jit": True,
        "compiler": "shell",
        "jit_options": {
            "flags": [flags],
            "verbose": False,
            "directory": os.path.join(directory, ""),
        },
    }


@contextmanager
def scratch() -> Iterator[Path]:
    """A scratch directory for the compiled functions of this block and of the processes it
    starts, removed with everything in it at the block's end: start and end the workers inside
    it, keep no function compiled inside it beyond it, and use it from one thread (it is told
    through the environment)."""
    previous = os.environ.get(ENV)
    with tempfile.TemporaryDirectory(prefix="mrseat-jit-") as d:
        os.environ[ENV] = d
        try:
            yield Path(d)
        finally:
            if previous is None:
                del os.environ[ENV]
            else:
                os.environ[ENV] = previous
