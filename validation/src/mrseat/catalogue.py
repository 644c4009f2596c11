"""What `SeatController.fmu` offers, read from its modelDescription.xml (fmpy's XML reader; no
binary is loaded): the strategies and every other enumerated parameter (`<Enumeration>` items:
value, name, and the description as the human label), every parameter with its type and range,
and the inputs and outputs. It is the one catalogue the scenarios are checked against and the
report takes its labels from; nothing here repeats a name or a range of the Rust tables.

A scenario names the strategy and every enumerated value by item name (``strategy =
"adrc_icsa_anfis"``, ``preset = "paper"``, ``sensors = "realistic"``) and sets any other
parameter by its FMU name; `Catalogue.start_values` turns that into the FMU's start values and
refuses an unknown name or a value outside the declared range or enumeration.
"""

from __future__ import annotations

import math
import numbers
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from fmpy.model_description import read_model_description

from mrseat import interface, sensors
from mrseat.scenarios import Variant

STRATEGY = "strategy"  # the parameter that selects the control law (a stable name, docs/design.md)
PRESET, SENSORS = "preset", "sensors"  # enumerations the default sweep varies
CAB = "cab_accelerometer"  # Boolean: realistic sensing with the cab floor accelerometer


class CatalogueError(ValueError):
    """A parameter, value or strategy that the modelDescription does not have."""


@dataclass(frozen=True)
class Item:
    """One value of an enumeration: its code, its name and its label (the description)."""

    value: int
    name: str
    label: str


@dataclass(frozen=True)
class Parameter:
    """A parameter of the FMU: FMI type (``Real``, ``Integer``, ``Boolean``, ``String``,
    ``Enumeration``), range, start and, for an enumeration, its items."""

    name: str
    type: str
    description: str
    start: str | None
    min: float | None = None
    max: float | None = None
    items: tuple[Item, ...] = ()

    def item(self, name: object) -> Item:
        for item in self.items:
            if item.name == name:
                return item
        raise CatalogueError(
            f"{self.name} = {name!r} is not a value of its enumeration; known: "
            + ", ".join(i.name for i in self.items)
        )

    def fmu_value(self, value: object) -> object:
        """``value`` as the FMU's start value, checked against the type and range."""
        if self.type == "Enumeration":
            return self.item(value).value
        if self.type == "String":
            if not isinstance(value, str):
                raise CatalogueError(f"{self.name} must be a string, got {value!r}")
            return value
        if self.type == "Boolean":
            if not isinstance(value, bool):
                raise CatalogueError(
                    f"{self.name} must be true or false, got {value!r}"
                )
            return value
        integer = self.type == "Integer"
        if isinstance(value, bool) or not isinstance(
            value, numbers.Integral if integer else numbers.Real
        ):
            raise CatalogueError(
                f"{self.name} must be {'an integer' if integer else 'a real number'}, "
                f"got {value!r}"
            )
        if not math.isfinite(value):
            raise CatalogueError(f"{self.name} must be finite, got {value!r}")
        if (self.min is not None and value < self.min) or (
            self.max is not None and value > self.max
        ):
            raise CatalogueError(
                f"{self.name} = {value!r} is outside its range "
                f"[{'-inf' if self.min is None else f'{self.min:g}'}, "
                f"{'inf' if self.max is None else f'{self.max:g}'}]"
            )
        return int(value) if integer else float(value)


@dataclass(frozen=True)
class Catalogue:
    """The parameters, inputs and outputs of one controller modelDescription."""

    source: str
    parameters: Mapping[str, Parameter]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def parameter(self, name: str) -> Parameter:
        p = self.parameters.get(name)
        if p is None:
            raise CatalogueError(
                f"{self.source} has no parameter {name!r}; its parameters: "
                + ", ".join(self.parameters)
            )
        return p

    def enumeration(self, name: str) -> tuple[Item, ...]:
        p = self.parameter(name)
        if p.type != "Enumeration":
            raise CatalogueError(
                f"{self.source}: parameter {name!r} is {p.type}, not an Enumeration "
                "(an FMU packed before the strategies became an <Enumeration>: rebuild "
                "it with `cargo run --release -p export`)"
            )
        return p.items

    @property
    def strategies(self) -> tuple[Item, ...]:
        return self.enumeration(STRATEGY)

    def strategy(self, name: str) -> Item:
        self.strategies  # noqa: B018 - the same error as above for a non-enumeration
        return self.parameter(STRATEGY).item(name)

    def label(self, parameter: str, name: str) -> str:
        """The human label of an enumeration value (its item's description, else its
        name)."""
        self.enumeration(parameter)
        item = self.parameter(parameter).item(name)
        return item.label or item.name

    def start_values(
        self, strategy: str, controller: Mapping[str, object]
    ) -> dict[str, object]:
        """The FMU start values of a scenario's strategy and parameters."""
        if STRATEGY in controller:
            raise CatalogueError(
                f"set the strategy as the scenario's `strategy`, not as a parameter "
                f"({controller[STRATEGY]!r})"
            )
        values = {STRATEGY: self.strategy(strategy).value}
        for name, value in controller.items():
            values[name] = self.parameter(name).fmu_value(value)
        return values

    def has_input(self, name: str) -> bool:
        return name in self.inputs


def _number(text: str | None) -> float | None:
    return None if text in (None, "") else float(text)


def from_model_description(md: object, source: str) -> Catalogue:
    """The catalogue of an fmpy `ModelDescription`."""
    parameters, inputs, outputs = {}, [], []
    for v in md.modelVariables:
        if v.causality == "input":
            inputs.append(v.name)
        elif v.causality == "output":
            outputs.append(v.name)
        elif v.causality == "parameter":
            declared = v.declaredType
            items = ()
            if v.type == "Enumeration" and declared is not None:
                items = tuple(
                    Item(int(i.value), i.name, i.description or "")
                    for i in declared.items
                )
            low = v.min if v.min is not None else getattr(declared, "min", None)
            high = v.max if v.max is not None else getattr(declared, "max", None)
            parameters[v.name] = Parameter(
                v.name,
                v.type,
                v.description or "",
                None if v.start is None else str(v.start),
                _number(low),
                _number(high),
                items,
            )
    return Catalogue(source, parameters, tuple(inputs), tuple(outputs))


def read_catalogue(path: str | Path) -> Catalogue:
    """The catalogue of a packed FMU (``.fmu``) or of a modelDescription.xml file."""
    path = Path(path)
    try:
        md = read_model_description(str(path), validate=False)
    except (OSError, zipfile.BadZipFile, ValueError) as e:
        raise CatalogueError(f"cannot read the modelDescription of {path}: {e}") from e
    return from_model_description(md, str(path))


def sensing_modes(cat: Catalogue) -> list[Variant]:
    """The sensing modes of the FMU, tagged as the tuned preset's keys: the first ``sensors``
    value (ideal) at the FMU's defaults, noise off; every other value with the master's sensor
    noise on and its variances told to the filters, without and (``cab_accelerometer``) with
    the cab floor accelerometer. One plain mode for an FMU without ``sensors``."""
    p = cat.parameters.get(SENSORS)
    if p is None or p.type != "Enumeration":
        return [Variant()]
    modes = [Variant(p.items[0].name, {}, False)]
    for i in p.items[1:]:
        settings = {SENSORS: i.name} | told(cat, True)
        if CAB in cat.parameters:
            modes.append(Variant(i.name, settings | {CAB: False}, True))
            modes.append(Variant(f"{i.name}_{CAB}", settings | {CAB: True}, True))
        else:
            modes.append(Variant(i.name, settings, True))
    return modes


def matrix_variants(cat: Catalogue, quick: bool) -> list[Variant]:
    """The controller settings the default sweep runs: every ``preset`` × every sensing mode
    (`sensing_modes`), or only the first of each (the FMU lists ``paper`` and ``ideal``
    first) when ``quick``; one plain variant for an FMU without these parameters."""
    presets = [None]
    p = cat.parameters.get(PRESET)
    if p is not None and p.type == "Enumeration":
        # preset = none runs the parameters as written: at the start values that is what
        # preset = tuned runs with ideal sensors, so the matrix does not repeat it.
        presets = [i.name for i in p.items if i.name != "none"]
    modes = sensing_modes(cat)
    if quick:
        presets, modes = presets[:1], modes[:1]
    variants = []
    for preset in presets:
        for mode in modes:
            first = {} if preset is None else {PRESET: preset}
            sensing = mode.controller or (
                {SENSORS: mode.tag} if SENSORS in cat.parameters else {}
            )
            tag = "_".join(x for x in (preset, mode.tag) if x)
            variants.append(Variant(tag, first | sensing, mode.sensor_noise))
    return variants


def told(cat: Catalogue, noise: bool) -> dict[str, float]:
    """With the master's sensor noise on: its variances for the controller's filters
    (`sensors.filter_variances`, the parameters this FMU has)."""
    if not noise:
        return {}
    told = sensors.filter_variances(interface.DEFAULT_STEP)
    return {k: v for k, v in told.items() if k in cat.parameters}


def noise_variants(cat: Catalogue) -> list[Variant]:
    """The sensor settings of the robustness matrix: noise off (the FMU's defaults, ideal
    sensing), and noise on with every other sensing mode (`sensing_modes`)."""
    return [Variant()] + [
        Variant(f"noisy_{m.tag}", m.controller, True) for m in sensing_modes(cat)[1:]
    ]
