"""Where the report reads from and writes to (inputs load lazily, once)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from .names import FIGURES_DIR, TRAINERS
from .reading import Unavailable, read_json
from .sweep_data import Sweep, load_sweep


@dataclass
class Inputs:
    """Where the report reads from and writes to; inputs load lazily, once."""

    models: Path
    damper: Path
    sweep_dir: Path
    out: Path
    robustness_dir: Path | None = None  # the robustness sweep (`--robustness`), if run
    noisy_models: tuple[Path, ...] = ()  # `train --force-noise` outputs
    ssp: Path = Path("validation/out/ssp")
    optimum: Path | None = None  # `python -m mrseat.optimum.matrix` output, if run
    paper_scale: Path | None = None  # `mrseat.table2_cluster` at the paper's protocol
    crosscheck: Path | None = None  # `python -m mrseat.crosscheck` output, if run
    ceiling: Path | None = (
        None  # `python -m mrseat.optimum.ceiling_matrix` output, if run
    )
    _cache: dict = field(default_factory=dict)

    def _load(self, key: str, fn: Callable[[], object]) -> object:
        if key not in self._cache:
            try:
                self._cache[key] = fn()
            except Unavailable as e:
                self._cache[key] = e
        value = self._cache[key]
        if isinstance(value, Unavailable):
            raise value
        return value

    def table2(self) -> dict:
        def load() -> dict:
            data = read_json(self.models / "table2.json")
            if not isinstance(data, dict) or not isinstance(
                data.get("summaries"), list
            ):
                raise Unavailable(
                    f"`{self.models / 'table2.json'}` has no list `summaries`"
                )
            return data

        return self._load("table2", load)

    def summaries(self) -> dict[str, dict]:
        """table2.json's per-trainer summaries by model stem."""
        by_name = {s.get("trainer"): s for s in self.table2()["summaries"]}
        out = {}
        for stem, _, name in TRAINERS:
            s = by_name.get(name, by_name.get(stem))
            if s is not None:
                out[stem] = s
        if not out:
            raise Unavailable(
                f"`{self.models / 'table2.json'}` has no summary of the trainers "
                + ", ".join(n for _, _, n in TRAINERS)
            )
        return out

    def sweep(self) -> Sweep:
        return self._load("sweep", lambda: load_sweep(self.sweep_dir))

    def robustness(self) -> Sweep:
        """The robustness matrix's sweep (`mrseat.sweep --robustness`)."""

        def load() -> Sweep:
            if self.robustness_dir is None:
                raise Unavailable(
                    "no robustness sweep given (`python -m mrseat.report --robustness "
                    "DIR`, the output of `python -m mrseat.sweep --robustness`)"
                )
            return load_sweep(self.robustness_dir)

        return self._load("robustness", load)

    @property
    def figures(self) -> Path:
        return self.out / FIGURES_DIR

    def figure_src(self, path: Path) -> str:
        return path.relative_to(self.out).as_posix()
