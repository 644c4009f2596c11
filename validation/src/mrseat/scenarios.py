"""Validation scenarios of the seat co-simulation (docs/equations.md, paper Sect. 5.2).

A `Scenario` fixes one run completely: the road (ISO 8608 class, speed, seed, synthesis
method, optional shock bump), the time grid (duration, dropped start, communication step)
and the control — a `SeatController.fmu` strategy with its parameters, or a constant current
applied by the master. A strategy and every enumerated parameter are named by their item
names in the FMU's modelDescription, any parameter by its FMU name (`mrseat.catalogue` checks
them against the packed FMU; this module does not read an FMU). The matrices:

- `paper_matrix`: speeds 1 and 2 m/s × random / shock road × every strategy of the FMU ×
  road seeds;
- `passive_sweep`: the same roads under constant currents 0, 0.25, …, 3 A, to find the best
  passive setting per speed and road (the baseline a user would pick instead of a
  controller);
- `robustness_matrix`: driver masses (``seat = {"m_b": …}``, the plant's `SeatParams`) × road
  classes × speeds × sensor noise off/on, every strategy and the constant currents per case
  (`tiny_robustness_matrix`: its CI version).

Scenarios load from a JSON or TOML file (`load_scenarios`)::

    [defaults]            # optional: applied to every scenario below
    duration = 60.0
    [[scenarios]]
    name = "v1_random_s0_icsa"
    speed = 1.0
    seed = 0
    strategy = "adrc_icsa_anfis"
    [scenarios.controller]  # SeatController.fmu parameters by name
    omega_c = 50.0
    [scenarios.damper]   # MRDamper.fmu start values
    tau = 0.005
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
import re
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from mrseat import interface, roads, seat_model

SPEEDS = (1.0, 2.0)  # m/s, Sect. 5.2
SEEDS = tuple(range(5))
PASSIVE_CURRENTS = tuple(0.25 * k for k in range(13))  # 0, 0.25, …, 3 A
DEFAULT_DURATION = 60.0  # s, long enough for a stable rms (docs/equations.md)
DEFAULT_DROP = 5.0  # s, start-up transient
DEFAULT_ROAD_RATE = (
    1000.0  # Hz; the road is sampled once and interpolated onto the step
)
QUICK = {"seeds": (0, 1), "duration": 20.0, "drop_first": 4.0}
QUICK_CURRENTS = tuple(0.5 * k for k in range(7))  # 0, 0.5, …, 3 A

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]*")
# Real fields of `Scenario`, stored as floats whatever number type they were given as.
_REALS = (
    "speed",
    "bump_height",
    "bump_length",
    "bump_time",
    "duration",
    "drop_first",
    "step",
    "road_rate",
    "current",
)


class ScenarioError(ValueError):
    """A scenario (or scenario file) that cannot be run, with the scenario's name."""


def _check(cond: bool, where: str, message: str) -> None:
    if not cond:
        raise ScenarioError(f"{where}: {message}")


def _real(where: str, name: str, value: object) -> float:
    _check(
        not isinstance(value, bool) and isinstance(value, numbers.Real),
        where,
        f"{name} must be a real number, got {value!r}",
    )
    _check(math.isfinite(value), where, f"{name} must be finite, got {value!r}")
    return float(value)


@dataclass(frozen=True, order=True)
class Road:
    """What a control runs on: every field of a scenario but its name, its seed and its
    control (the road, the time grid, the coupling, the damper). Runs on one `Road` with one
    `Control` differ only in their seed."""

    road_class: str
    speed: float  # m/s
    shock: bool
    road_method: str
    bump: (
        tuple[float, float, float] | None
    )  # (height m, length m, start s) with a shock
    duration: float  # s
    drop_first: float  # s
    step: float  # s
    road_rate: float  # Hz
    force_hold: str
    damper: tuple[tuple[str, object], ...]  # MRDamper start values, sorted by name
    # plant parameters (`seat_model.SeatParams` fields) set by the scenario, sorted by name
    seat: tuple[tuple[str, float], ...] = ()

    @property
    def kind(self) -> str:
        return "shock" if self.shock else "random"


@dataclass(frozen=True)
class Control:
    """What is compared on a road: a controller strategy with its parameters (sorted by
    name), or a constant current from the master."""

    strategy: str | None
    current: float | None
    controller: tuple[tuple[str, object], ...] = ()
    sensor_noise: bool = False
    noise_seed: int | None = None

    def sort_key(self) -> tuple:
        return (
            self.strategy is None,
            self.strategy or "",
            -1.0 if self.current is None else self.current,
            repr(self.controller),
            self.sensor_noise,
            -1 if self.noise_seed is None else self.noise_seed,
        )


@dataclass(frozen=True)
class Scenario:
    """One co-simulation run. Exactly one of ``strategy`` (controller FMU) and ``current``
    (constant current applied by the master, A) is set."""

    name: str
    speed: float  # m/s
    seed: int  # road seed
    road_class: str = "D"  # ISO 8608 class A-H
    road_method: str = "harmonic"  # roads.METHODS
    shock: bool = False  # add the bump of roads.bump
    bump_height: float = roads.BUMP_HEIGHT  # m (negative: a pothole)
    bump_length: float = roads.BUMP_LENGTH  # m
    # s, start of the bump; None: the bump centred in the kept window
    bump_time: float | None = None
    duration: float = DEFAULT_DURATION  # s
    drop_first: float = DEFAULT_DROP  # s dropped before the metrics
    step: float = interface.DEFAULT_STEP  # s, communication step
    road_rate: float = DEFAULT_ROAD_RATE  # Hz, sampling of the generated road
    force_hold: str = interface.FORCE_HOLDS[0]
    strategy: str | None = None  # an item name of the FMU's `strategy` enumeration
    current: float | None = None
    # SeatController.fmu parameters by name (enumerations by item name)
    controller: Mapping[str, object] = field(default_factory=dict)
    damper: Mapping[str, object] = field(default_factory=dict)  # MRDamper start values
    # plant parameters by `seat_model.SeatParams` field (e.g. {"m_b": 55.0}); the rest Table 3
    seat: Mapping[str, float] = field(default_factory=dict)
    # Seeded noise and bias on what the master feeds the controller (`mrseat.sensors`);
    # its seed: ``noise_seed``, or the road seed when None.
    sensor_noise: bool = False
    noise_seed: int | None = None

    def __post_init__(self) -> None:
        name = self.name
        _check(
            isinstance(name, str) and _NAME.fullmatch(name) is not None,
            f"scenario {name!r}",
            "name must start with a letter or digit and hold only letters, digits and "
            "'_.+-' (it names the output files)",
        )
        where = f"scenario {name!r}"
        speed = _real(where, "speed", self.speed)
        _check(speed > 0.0, where, f"speed must be > 0 m/s, got {self.speed!r}")
        _check(
            isinstance(self.seed, numbers.Integral)
            and not isinstance(self.seed, bool)
            and self.seed >= 0,
            where,
            f"seed must be an integer >= 0, got {self.seed!r}",
        )
        _check(
            isinstance(self.road_class, str)
            and len(self.road_class) == 1
            and self.road_class.upper() in roads.ROAD_CLASSES,
            where,
            f"road_class must be one ISO 8608 class letter A-H, got {self.road_class!r}",
        )
        object.__setattr__(self, "road_class", self.road_class.upper())
        _check(
            self.road_method in roads.METHODS,
            where,
            f"road_method must be one of {roads.METHODS}, got {self.road_method!r}",
        )
        _check(
            isinstance(self.shock, bool),
            where,
            f"shock must be true or false, got {self.shock!r}",
        )
        duration = _real(where, "duration", self.duration)
        _check(duration > 0.0, where, f"duration must be > 0 s, got {self.duration!r}")
        drop = _real(where, "drop_first", self.drop_first)
        _check(
            0.0 <= drop < duration,
            where,
            f"drop_first must be in [0, duration = {duration:g}) s, got {self.drop_first!r}",
        )
        step = _real(where, "step", self.step)
        _check(step > 0.0, where, f"step must be > 0 s, got {self.step!r}")
        _check(
            step <= duration,
            where,
            f"step {step:g} s is larger than the duration {duration:g} s",
        )
        n = round(duration / step)
        _check(
            abs(n * step - duration) <= 1e-9 * duration,
            where,
            f"duration {duration:g} s is not a whole number of steps of {step:g} s",
        )
        rate = _real(where, "road_rate", self.road_rate)
        _check(rate > 0.0, where, f"road_rate must be > 0 Hz, got {self.road_rate!r}")
        _check(
            rate * duration >= 1.0,
            where,
            f"road_rate {rate:g} Hz gives fewer than 2 road samples",
        )
        _check(
            self.force_hold in interface.FORCE_HOLDS,
            where,
            f"force_hold must be one of {interface.FORCE_HOLDS}, got {self.force_hold!r}",
        )
        _real(where, "bump_height", self.bump_height)
        length = _real(where, "bump_length", self.bump_length)
        _check(
            length > 0.0, where, f"bump_length must be > 0 m, got {self.bump_length!r}"
        )
        if self.bump_time is not None:
            _check(
                _real(where, "bump_time", self.bump_time) >= 0.0,
                where,
                f"bump_time must be >= 0 s, got {self.bump_time!r}",
            )
        if self.shock:
            end = self.bump_start + length / speed
            _check(
                self.bump_start >= 0.0 and end <= duration,
                where,
                f"the bump [{self.bump_start:g}, {end:g}] s does not fit in the "
                f"duration {duration:g} s",
            )
        self._check_control(where)
        for name in _REALS:
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, float(value))

    def _check_control(self, where: str) -> None:
        _check(
            (self.strategy is None) != (self.current is None),
            where,
            "set exactly one of strategy (controller FMU) and current (constant current)",
        )
        object.__setattr__(
            self, "controller", _parameters(where, "controller", self.controller, True)
        )
        object.__setattr__(
            self, "damper", _parameters(where, "damper", self.damper, False)
        )
        object.__setattr__(self, "seat", _seat(where, self.seat))
        _check(
            isinstance(self.sensor_noise, bool),
            where,
            f"sensor_noise must be true or false, got {self.sensor_noise!r}",
        )
        _check(
            self.noise_seed is None
            or (
                isinstance(self.noise_seed, numbers.Integral)
                and not isinstance(self.noise_seed, bool)
                and self.noise_seed >= 0
            ),
            where,
            f"noise_seed must be an integer >= 0, got {self.noise_seed!r}",
        )
        _check(
            self.strategy is not None or not self.sensor_noise,
            where,
            "sensor_noise is on but the scenario runs a constant current (no controller)",
        )
        if self.strategy is not None:
            _check(
                isinstance(self.strategy, str) and _NAME.fullmatch(self.strategy),
                where,
                f"strategy must be the name of a strategy of the FMU, got {self.strategy!r}",
            )
        else:
            current = _real(where, "current", self.current)
            _check(
                current >= 0.0,
                where,
                f"current must be >= 0 A (at most the damper's I_max), got {self.current!r}",
            )
            _check(
                not self.controller,
                where,
                "controller parameters are set but the scenario runs a constant current",
            )

    @property
    def bump_start(self) -> float:
        """Start of the bump (s): ``bump_time``, or the bump centred in the kept window."""
        if self.bump_time is not None:
            return float(self.bump_time)
        centre = self.drop_first + 0.5 * (self.duration - self.drop_first)
        return centre - 0.5 * self.bump_length / self.speed

    @property
    def uses_controller(self) -> bool:
        return self.strategy is not None

    @property
    def control_label(self) -> str:
        if self.strategy is not None:
            return self.strategy
        return f"constant_{self.current:g}A"

    @property
    def road_label(self) -> str:
        return "shock" if self.shock else "random"

    @property
    def road(self) -> Road:
        """Every field but name, seed and control (the bump by its resolved start)."""
        bump = (
            (self.bump_height, self.bump_length, self.bump_start)
            if self.shock
            else None
        )
        return Road(
            self.road_class,
            self.speed,
            self.shock,
            self.road_method,
            bump,
            self.duration,
            self.drop_first,
            self.step,
            self.road_rate,
            self.force_hold,
            tuple(self.damper.items()),
            tuple(self.seat.items()),
        )

    @property
    def control(self) -> Control:
        return Control(
            self.strategy,
            self.current,
            tuple(self.controller.items()),
            self.sensor_noise,
            self.noise_seed,
        )

    @property
    def seat_params(self) -> seat_model.SeatParams:
        """The plant: Table 3 with the fields ``seat`` sets."""
        return seat_model.SeatParams(**self.seat)

    @property
    def effective_noise_seed(self) -> int:
        return self.seed if self.noise_seed is None else self.noise_seed

    @property
    def identity(self) -> tuple[Road, Control]:
        """Every field but name and seed: scenarios with one identity are the same run up
        to the road seed, and are grouped as the seeds of one row."""
        return self.road, self.control

    def samples(self) -> interface.RoadSamples:
        """The road of this scenario over ``[0, duration]``, sampled at ``road_rate``."""
        profile = roads.road_profile(
            self.road_class,
            self.speed,
            self.duration,
            self.road_rate,
            self.seed,
            self.road_method,
        )
        z0 = profile.z0
        if self.shock:
            z0 = roads.add_bump(
                profile.t,
                z0,
                self.speed,
                self.bump_start,
                self.bump_height,
                self.bump_length,
            )
        return interface.RoadSamples(profile.t, z0)

    def to_dict(self) -> dict[str, object]:
        """Plain data, as `scenario_from_dict` reads it (None fields left out)."""
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name in ("controller", "damper", "seat"):
                value = dict(value)
                if not value:
                    continue
            elif value is None or (f.name == "sensor_noise" and not value):
                continue
            out[f.name] = value
        return out


def _parameters(where: str, what: str, values: object, strings: bool) -> _FrozenMap:
    """FMU start values by name (reals, booleans and, with ``strings``, strings: names of
    enumeration items, file names), as a sorted frozen mapping."""
    _check(isinstance(values, Mapping), where, f"{what} must be a mapping")
    for key, value in values.items():
        _check(
            isinstance(key, str),
            where,
            f"{what} parameter name {key!r} is not a string",
        )
        if not isinstance(value, bool) and not (strings and isinstance(value, str)):
            _real(where, f"{what} parameter {key}", value)
    return _FrozenMap(sorted(values.items()))


_SEAT_FIELDS = tuple(f.name for f in dataclasses.fields(seat_model.SeatParams))


def _seat(where: str, values: object) -> _FrozenMap:
    """Plant parameters by `SeatParams` field, as floats; checked by building them."""
    _check(isinstance(values, Mapping), where, "seat must be a mapping")
    unknown = sorted(set(values) - set(_SEAT_FIELDS))
    _check(
        not unknown,
        where,
        f"seat has no parameter {', '.join(map(repr, unknown))} (it has "
        f"{', '.join(_SEAT_FIELDS)})",
    )
    reals = {k: _real(where, f"seat parameter {k}", v) for k, v in values.items()}
    try:
        seat_model.SeatParams(**reals)
    except ValueError as e:
        raise ScenarioError(f"{where}: {e}") from None
    return _FrozenMap(sorted(reals.items()))


class _FrozenMap(Mapping):
    """A read-only, hashable mapping."""

    __slots__ = ("_items",)

    def __init__(self, items: Iterable[tuple[str, object]]) -> None:
        self._items = dict(items)

    def __getitem__(self, key: str) -> object:
        return self._items[key]

    def __iter__(self):
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return hash(tuple(self._items.items()))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Mapping) and dict(self) == dict(other)

    def __repr__(self) -> str:
        return repr(self._items)


def scenario_name(speed: float, shock: bool, seed: int, control: str) -> str:
    return f"v{speed:g}_{'shock' if shock else 'random'}_s{seed}_{control}"


def paper_matrix(
    strategies: Sequence[str],
    seeds: Sequence[int] = SEEDS,
    speeds: Sequence[float] = SPEEDS,
    controller: Mapping[str, object] | None = None,
    **common: object,
) -> list[Scenario]:
    """Speeds × random/shock × ``strategies`` (item names of the FMU's enumeration) × seeds,
    all on the controller FMU with the parameters ``controller``. ``common`` are further
    `Scenario` fields (duration, step, road_class, …)."""
    return [
        Scenario(
            name=scenario_name(v, shock, seed, s),
            speed=v,
            seed=seed,
            shock=shock,
            strategy=s,
            controller=dict(controller or {}),
            **common,
        )
        for v in speeds
        for shock in (False, True)
        for s in strategies
        for seed in seeds
    ]


def passive_sweep(
    currents: Sequence[float] = PASSIVE_CURRENTS,
    seeds: Sequence[int] = SEEDS,
    speeds: Sequence[float] = SPEEDS,
    **common: object,
) -> list[Scenario]:
    """The roads of `paper_matrix` under each constant current, applied by the master."""
    return [
        Scenario(
            name=scenario_name(v, shock, seed, f"I{i:.2f}A"),
            speed=v,
            seed=seed,
            shock=shock,
            current=float(i),
            **common,
        )
        for v in speeds
        for shock in (False, True)
        for i in currents
        for seed in seeds
    ]


@dataclass(frozen=True)
class Variant:
    """A setting of the controller that `default_matrix` runs every strategy under: FMU
    parameters by name (e.g. ``{"preset": "tuned", "sensors": "realistic"}``), the
    master's sensor noise, and the tag its scenario names carry."""

    tag: str = ""
    controller: Mapping[str, object] = field(default_factory=dict)
    sensor_noise: bool = False


def default_matrix(
    strategies: Sequence[str],
    quick: bool = False,
    variants: Sequence[Variant] = (Variant(),),
) -> list[Scenario]:
    """`paper_matrix` of ``strategies`` (the FMU's, `mrseat.catalogue`) under each of
    ``variants``, and `passive_sweep`, at the defaults or at a small budget."""
    budget = QUICK if quick else {}
    runs = []
    for v in variants:
        for s in paper_matrix(strategies, controller=v.controller, **budget):
            name = s.name + (f"_{v.tag}" if v.tag else "")
            runs.append(dataclasses.replace(s, name=name, sensor_noise=v.sensor_noise))
    currents = QUICK_CURRENTS if quick else PASSIVE_CURRENTS
    return runs + passive_sweep(currents, **budget)


# Robustness matrix (docs/equations.md): what a seat must survive.
ROBUST_MASSES = (55.0, 80.0, 110.0)  # kg, driver m_b
ROBUST_CLASSES = ("C", "D", "E")
ROBUST_SPEEDS = (0.5, 1.0, 2.0, 3.0)  # m/s
ROBUST = {"seeds": (0,), "duration": 30.0, "drop_first": 5.0}
# CI: two masses, one class and speed, short runs, three currents.
ROBUST_TINY = {
    "masses": (55.0, 110.0),
    "classes": ("D",),
    "speeds": (1.0,),
    "currents": (0.0, 1.0, 2.0),
    "seeds": (0,),
    "duration": 4.0,
    "drop_first": 1.0,
}


def robustness_matrix(
    strategies: Sequence[str],
    masses: Sequence[float] = ROBUST_MASSES,
    classes: Sequence[str] = ROBUST_CLASSES,
    speeds: Sequence[float] = ROBUST_SPEEDS,
    currents: Sequence[float] = PASSIVE_CURRENTS,
    seeds: Sequence[int] = ROBUST["seeds"],
    noise: Sequence[Variant] = (Variant(),),
    **common: object,
) -> list[Scenario]:
    """Driver masses × road classes × speeds (random roads): every strategy at the FMU's
    defaults (the tuned preset, tuned for 80 kg on class D) under each setting of
    ``noise``, and the constant ``currents`` (the case's own best constant current), for
    each road seed (``noise``: `catalogue.noise_variants`, the FMU's sensor settings).
    ``common``: further `Scenario` fields (duration, drop_first, …)."""
    common = {
        "duration": ROBUST["duration"],
        "drop_first": ROBUST["drop_first"],
    } | common
    out = []
    for m in masses:
        for c in classes:
            for v in speeds:
                case = f"m{m:g}_{c}_v{v:g}"
                base = {"speed": v, "road_class": c, "seat": {"m_b": float(m)}}
                for seed in seeds:
                    for s in strategies:
                        for n in noise:
                            tag = f"_{n.tag}" if n.tag else ""
                            out.append(
                                Scenario(
                                    name=f"rob_{case}_s{seed}_{s}{tag}",
                                    seed=seed,
                                    strategy=s,
                                    controller=dict(n.controller),
                                    sensor_noise=n.sensor_noise,
                                    **base,
                                    **common,
                                )
                            )
                    for i in currents:
                        out.append(
                            Scenario(
                                name=f"rob_{case}_s{seed}_I{i:.2f}A",
                                seed=seed,
                                current=float(i),
                                **base,
                                **common,
                            )
                        )
    return out


def tiny_robustness_matrix(
    strategies: Sequence[str], noise: Sequence[Variant] = (Variant(),)
) -> list[Scenario]:
    """The CI version of `robustness_matrix` (`ROBUST_TINY`)."""
    t = dict(ROBUST_TINY)
    return robustness_matrix(
        strategies,
        t.pop("masses"),
        t.pop("classes"),
        t.pop("speeds"),
        t.pop("currents"),
        t.pop("seeds"),
        noise,
        **t,
    )


_FIELDS = {f.name for f in dataclasses.fields(Scenario)}


def scenario_from_dict(
    data: Mapping[str, object], defaults: Mapping[str, object] | None = None
) -> Scenario:
    """A `Scenario` from plain data (``controller`` and ``damper`` as tables), with
    ``defaults`` under it; unknown keys are errors that name the scenario."""
    merged = {**(defaults or {}), **data}
    where = f"scenario {merged.get('name', '<unnamed>')!r}"
    unknown = sorted(set(merged) - _FIELDS)
    _check(not unknown, where, f"unknown key(s) {', '.join(unknown)}")
    _check("name" in merged, where, "a scenario needs a name")
    missing = sorted({"speed", "seed"} - set(merged))
    _check(not missing, where, f"missing {', '.join(missing)}")
    return Scenario(**merged)


def load_scenarios(path: str | Path) -> list[Scenario]:
    """Scenarios from a JSON (``.json``) or TOML (``.toml``) file: a list ``scenarios``
    and an optional table ``defaults``. Names must be unique."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(f"scenario file {path}: {e.strerror or e}") from None
    try:
        if path.suffix == ".json":
            data = json.loads(text)
        elif path.suffix == ".toml":
            data = tomllib.loads(text)
        else:
            raise ScenarioError(
                f"scenario file {path}: unknown format {path.suffix!r} (.json or .toml)"
            )
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as e:
        raise ScenarioError(f"scenario file {path}: {e}") from None
    where = f"scenario file {path}"
    _check(isinstance(data, Mapping), where, "the top level must be a table/object")
    unknown = sorted(set(data) - {"defaults", "scenarios"})
    _check(not unknown, where, f"unknown top-level key(s) {', '.join(unknown)}")
    defaults = data.get("defaults", {})
    items = data.get("scenarios")
    _check(isinstance(defaults, Mapping), where, "defaults must be a table")
    _check(
        isinstance(items, list)
        and len(items) > 0
        and all(isinstance(s, Mapping) for s in items),
        where,
        "scenarios must be a non-empty list of tables",
    )
    try:
        scenarios = [scenario_from_dict(item, defaults) for item in items]
    except (TypeError, ScenarioError) as e:
        raise ScenarioError(f"{where}: {e}") from None
    names = [s.name for s in scenarios]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    _check(not duplicates, where, f"duplicate scenario name(s) {', '.join(duplicates)}")
    return scenarios


def write_scenarios(scenarios: Sequence[Scenario], path: str | Path) -> Path:
    """The scenarios as a JSON file that `load_scenarios` reads back."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {"scenarios": [s.to_dict() for s in scenarios]}
    path.write_text(json.dumps(payload, indent=1) + "\n", encoding="utf-8")
    return path
