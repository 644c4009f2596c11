"""The sweep's ok runs grouped by road (`Road`) and control (`Control`), the labels of the
controls from the controller's modelDescription and strategy table."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from mrseat import catalogue, figures
from mrseat.interface import (
    CONTROLLER_DESCRIPTION,
    CONTROLLER_STRATEGIES,
    NUMERIC_METRICS,
)
from mrseat.scenarios import Control, Road, Scenario, ScenarioError, load_scenarios

from .names import BEST_PASSIVE, NAMED, PAPER_SETTINGS, PASSIVE
from .paper import PAPER_ROAD_CLASS
from .reading import Unavailable, number, read_rows
from .stats import Stats


@dataclass(frozen=True)
class Row:
    """One row of a road's strategy table: the long label (strategy and settings), the short
    label, the variant (what the run sets; `None` for a run without a controller), the colour
    key, the metrics and the control (`None` for the best passive current)."""

    label: str
    short: str
    variant: str | None
    key: str
    metrics: dict[str, Stats]
    control: Control | None = None


@dataclass
class Sweep:
    """The sweep's ok runs grouped by road and control, with the names of the runs (for
    their series files) and the scenarios where present."""

    directory: Path
    runs: dict[Road, dict[Control, dict[str, Stats]]]
    names: dict[tuple[Road, Control, int], str]
    scenarios: dict[str, Scenario]
    catalogue: catalogue.Catalogue | None  # None when no controller ran
    #: Each strategy's short label (tables, legends), by item name.
    short_labels: dict[str, str]

    @property
    def roads(self) -> list[Road]:
        return sorted(self.runs)

    def label(self, road: Road) -> str:
        """``1 m/s random`` with the class, duration and step only where the roads of
        the sweep need them to be told apart."""
        roads = self.roads
        text = f"{road.speed:g} m/s {road.kind}"
        if road.road_class != PAPER_ROAD_CLASS or any(
            r.road_class != PAPER_ROAD_CLASS for r in roads
        ):
            text += f", class {road.road_class}"
        text += "".join(f", {k} = {v:g}" for k, v in road.seat)
        kind = (road.road_class, road.speed, road.shock)
        if sum(1 for r in roads if (r.road_class, r.speed, r.shock) == kind) > 1:
            text += f", {road.duration:g} s at {1e3 * road.step:g} ms"
        return text

    def paper_control(self, road: Road, s: str) -> Control | None:
        """The run of strategy ``s`` as the paper runs it: no parameter set by the scenario
        but the paper's settings (`PAPER_SETTINGS`), no sensor noise."""
        matches = [
            c
            for c in self.runs[road]
            if c.strategy == s
            and not c.sensor_noise
            and all(PAPER_SETTINGS.get(k) == v for k, v in c.controller)
        ]
        if len(matches) > 1:
            raise ScenarioError(
                f"{road}: several runs of {s} count as the paper's: {matches}"
            )
        return matches[0] if matches else None

    def strategy(self, road: Road, s: str) -> dict[str, Stats] | None:
        """Strategy ``s`` as the paper runs it (`paper_control`), its metrics."""
        c = self.paper_control(road, s)
        return None if c is None else self.runs[road][c]

    def best_passive(self, road: Road) -> tuple[float, dict[str, Stats]] | None:
        """The constant current with the lowest mean rms driver acceleration over its
        seeds (the rule of `mrseat.sweep.best_passive`), and its metrics."""
        currents = [c for c in self.runs[road] if c.current is not None]
        if not currents:
            return None
        best = min(currents, key=lambda c: self.runs[road][c]["rms_driver_acc"].mean)
        return best.current, self.runs[road][best]

    def controllers(self, road: Road) -> list[Control]:
        """The strategy runs of a road, in the order of the FMU's enumeration."""
        controls = [c for c in self.runs[road] if c.strategy is not None]
        if controls:
            order = {item.name: k for k, item in enumerate(self.catalogue.strategies)}
            controls.sort(key=lambda c: (order[c.strategy], c.sort_key()))
        return controls

    def control_rows(self, road: Road) -> list[tuple[str, str, dict[str, Stats]]]:
        """The rows of a road's strategy table: the passive strategies, the best passive current,
        then every other controller that ran (a strategy run with parameters set by its
        scenario is its own row, labelled with them)."""
        return [(r.label, r.key, r.metrics) for r in self.rows(road)]

    def rows(self, road: Road) -> list[Row]:
        """`control_rows` with each row's short label and variant."""
        controls = self.controllers(road)
        passive = [c for c in controls if c.strategy in PASSIVE]
        rows = [self._row(road, c) for c in passive]
        if (bp := self.best_passive(road)) is not None:
            rows.append(
                Row(
                    f"{BEST_PASSIVE} ({bp[0]:g} A)",
                    f"{BEST_PASSIVE} ({bp[0]:g} A)",
                    None,
                    figures.BEST_PASSIVE,
                    bp[1],
                )
            )
        rows += [self._row(road, c) for c in controls if c not in passive]
        return rows

    def _row(self, road: Road, c: Control) -> Row:
        return Row(
            self.control_label(c),
            self.short_label(c.strategy),
            self.variant(c),
            c.strategy,
            self.runs[road][c],
            c,
        )

    def label_of(self, strategy: str) -> str:
        """A strategy's label: its item's description in the modelDescription."""
        return self.catalogue.label(catalogue.STRATEGY, strategy)

    def short_label(self, strategy: str) -> str:
        """A strategy's short label (the strategy table's), e.g. ``SH-ADD``."""
        return self.short_labels[strategy]

    def strategy_legend(self) -> list[str]:
        """``short label: description`` of every strategy that ran, in the FMU's order, and
        of the best constant current."""
        ran = {c.strategy for controls in self.runs.values() for c in controls}
        return [
            f"{self.short_label(i.name)}: {i.label or i.name}"
            for i in self.catalogue.strategies
            if i.name in ran
        ] + [f"{BEST_PASSIVE}: the constant current of the road's lowest rms"]

    def variant(self, c: Control) -> str:
        """What a control's scenario sets (`settings`), said once beside its strategy's short
        label; ``FMU defaults`` when nothing."""
        return ", ".join(self.settings(c)) or "FMU defaults"

    @staticmethod
    def settings(c: Control) -> list[str]:
        """The parameters a control's scenario sets (`name = value`, enumerated ones by their
        item names, e.g. `preset = paper`, reals to 4 digits) and its sensor noise."""
        extra = [
            f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
            for k, v in c.controller
        ]
        if c.sensor_noise:
            extra.append(
                "sensor noise"
                + ("" if c.noise_seed is None else f" (seed {c.noise_seed})")
            )
        return extra

    def control_label(self, c: Control) -> str:
        """A strategy's label with `settings`."""
        extra = self.settings(c)
        label = self.label_of(c.strategy)
        return label + (" (" + ", ".join(extra) + ")" if extra else "")

    def series_path(self, road: Road, control: Control, seed: int) -> Path | None:
        name = self.names.get((road, control, seed))
        if name is None:
            return None
        path = self.directory / "series" / f"{name}.csv"
        return path if path.is_file() else None


def load_sweep(directory: Path) -> Sweep:
    """The sweep's ``metrics.csv`` and ``scenarios.json``: the ok runs grouped by their
    scenario's identity (`Scenario.identity`), one value per road seed."""
    if not directory.is_dir():
        raise Unavailable(f"the sweep directory `{directory}` does not exist")
    rows = [r for r in read_rows(directory / "metrics.csv") if r["status"] == "ok"]
    if not rows:
        raise Unavailable(f"`{directory / 'metrics.csv'}` has no run with status ok")
    scenarios = {s.name: s for s in load_scenarios(directory / "scenarios.json")}
    values: dict[Road, dict[Control, dict[str, dict[int, float]]]] = {}
    names: dict[tuple[Road, Control, int], str] = {}
    for row in rows:
        sc = scenarios[row["name"]]
        road, control = sc.identity
        key = (road, control, sc.seed)
        if key in names:
            raise ScenarioError(
                f"`{directory}`: runs {names[key]!r} and {sc.name!r} are the same "
                f"scenario (one identity and road seed {sc.seed})"
            )
        names[key] = sc.name
        by_metric = values.setdefault(road, {}).setdefault(control, {})
        for m in NUMERIC_METRICS:
            by_metric.setdefault(m, {})[sc.seed] = number(row[m])
    runs = {
        road: {c: {m: Stats(v) for m, v in ms.items()} for c, ms in controls.items()}
        for road, controls in values.items()
    }
    cat, short = None, {}
    if any(s.strategy is not None for s in scenarios.values()):
        cat = catalogue.read_catalogue(directory / CONTROLLER_DESCRIPTION)
        for name in NAMED:
            cat.strategy(name)
        short = read_short_labels(directory / CONTROLLER_STRATEGIES, cat)
    return Sweep(directory, runs, names, scenarios, cat, short)


def read_short_labels(path: Path, cat: catalogue.Catalogue) -> dict[str, str]:
    """Item name → short label from the strategy table; every strategy of the catalogue must
    have one."""
    try:
        rows = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise ScenarioError(
            f"cannot read the controller's strategy table `{path}` ({e}); rerun the sweep "
            "with FMUs packed by this version"
        ) from e
    short = {r["name"]: r["label"] for r in rows}
    missing = [i.name for i in cat.strategies if i.name not in short]
    if missing:
        raise ScenarioError(f"`{path}` has no row for the strategies {missing}")
    return short
