//! `SeatSuspension.ssp` (SSP 1.0): the plant, the controller and the damper wired in closed loop,
//! with three named parameter sets: `nominal` (the nominal scenario), `paper` (the paper's
//! controller: ICSA-ANFIS-ADRC with `preset` = paper) and `tuned` (the default strategy with
//! `preset` = tuned). Every connector and parameter
//! is checked against the variable table of its FMU, so the system cannot name a variable that does
//! not exist, and every value is written as its variable's own type: `ssv:Real`, `ssv:Integer`,
//! `ssv:Boolean`, `ssv:String`, and `ssv:Enumeration` by item name for an FMI 2.0 Enumeration.
//!
//! Where the values are bound: libcosim (libcosimpy 0.0.6) and Ecos (ecospy 0.7.2) drop FMI 2.0
//! Enumeration variables when they load an FMU, and both stop at an `ssv:Enumeration` in a
//! component's parameter binding (libcosim aborts the process in its SSP parser, Ecos throws
//! "Unknown XML node in ssv:Parameter encountered!"). They read the components' bindings only.
//! So the values of Real, Integer, Boolean and String variables are bound to their component
//! (every engine applies them), and the Enumeration values are bound to the system under their
//! hierarchical names `<component>.<variable>` (SSP 1.0: a binding of a system names the variables
//! of its elements so, and takes precedence over the elements' own bindings), which those two
//! engines skip. A set bound in both places has the same name in both.
//!
//! SSP 1.0 applies every binding of an element in order, the later ones taking priority; the
//! engines that pick one set by name (Ecos, libcosim's named configurations) apply that one only.
//! The sets are written so that both readings give the nominal system unless a set is chosen: the
//! component values are the same in every set, and `tuned` (the controller's default preset) is the
//! last system binding. libcosimpy applies each component's first binding, `nominal`.

use anyhow::{Context, Result, bail};
use fmi2_slave::xml::escape;
use fmi2_slave::{BaseType, Causality, Kind, ModelInfo, Variable};

use crate::Entry;

/// A start value of a parameter set, typed as the variable it sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
    /// An item of the variable's enumeration type, by name.
    Enumeration(&'static str),
}

/// The closed loop: `(from FMU, output) → (to FMU, input)`. The plant's outputs depend on its state
/// only, so a Jacobi master meets no algebraic loop.
pub const CONNECTIONS: &[(&str, &str, &str, &str)] = &[
    (
        "SeatCab",
        "seat_displacement",
        "SeatController",
        "seat_displacement",
    ),
    (
        "SeatCab",
        "seat_velocity",
        "SeatController",
        "seat_velocity",
    ),
    (
        "SeatCab",
        "seat_acceleration",
        "SeatController",
        "seat_acceleration",
    ),
    ("SeatCab", "stroke", "SeatController", "stroke"),
    (
        "SeatCab",
        "stroke_velocity",
        "SeatController",
        "stroke_velocity",
    ),
    ("SeatCab", "stroke", "MRDamper", "stroke"),
    ("SeatCab", "stroke_velocity", "MRDamper", "stroke_velocity"),
    ("SeatController", "current", "MRDamper", "current"),
    ("MRDamper", "force", "SeatCab", "damper_force"),
];

/// Outputs exposed beyond the wiring (what a user plots).
const EXTRA_OUTPUTS: &[(&str, &str)] = &[
    ("SeatCab", "driver_acceleration"),
    ("SeatCab", "cab_acceleration"),
    ("SeatCab", "base_displacement"),
];

/// The nominal scenario: ISO 8608 class D at 1 m/s, road seed 0 (the plant's built-in road), 60 s,
/// the controller at its defaults, the damper of Table 1. Its Enumeration values must equal the
/// FMUs' start values (checked), so that the engines that cannot set enumerations run it too.
/// The road runs 1 s longer than the experiment for masters whose summed time overshoots the stop
/// time by a step (fmpy's `simulate_ssp`); at 1 m/s its first 60 s are those of a 60 s road.
pub const NOMINAL: &[(&str, &str, Value)] = &[
    ("SeatCab", "road_generator", Value::Boolean(true)),
    ("SeatCab", "road_class", Value::Enumeration("D")),
    ("SeatCab", "road_speed", Value::Real(1.0)),
    ("SeatCab", "road_seed", Value::Integer(0)),
    ("SeatCab", "road_duration", Value::Real(61.0)),
    ("SeatCab", "road_rate", Value::Real(1000.0)),
];

/// A named parameter set: the nominal scenario plus `extra` (which may override nominal values).
pub struct ParameterSet {
    pub name: &'static str,
    pub description: &'static str,
    pub extra: &'static [(&'static str, &'static str, Value)],
}

/// The parameter sets, in binding order (see the module documentation for why `tuned` is last).
pub const SETS: &[ParameterSet] = &[
    ParameterSet {
        name: "nominal",
        description: "Nominal scenario: ISO 8608 class D, 1 m/s, road seed 0, 60 s; the controller at its defaults",
        extra: &[],
    },
    ParameterSet {
        name: "paper",
        description: "Nominal scenario with the paper's controller: strategy = adrc_icsa_anfis, preset = paper (the paper's reading of the parameters that say so)",
        extra: &[
            ("SeatController", "preset", Value::Enumeration("paper")),
            (
                "SeatController",
                "strategy",
                Value::Enumeration("adrc_icsa_anfis"),
            ),
        ],
    },
    ParameterSet {
        name: "tuned",
        description: "Nominal scenario with the controller's defaults written: the default strategy, preset = tuned (the values tuned for the sensor configuration)",
        extra: &[
            ("SeatController", "preset", Value::Enumeration("tuned")),
            (
                "SeatController",
                "strategy",
                Value::Enumeration(seat_controller::DEFAULT_STRATEGY),
            ),
        ],
    },
];

impl ParameterSet {
    /// Every value of the set: the nominal ones, then `extra` (an extra value replaces a nominal one).
    pub fn values(&self) -> Vec<(&'static str, &'static str, Value)> {
        let mut values: Vec<_> = NOMINAL
            .iter()
            .filter(|n| !self.extra.iter().any(|e| e.0 == n.0 && e.1 == n.1))
            .copied()
            .collect();
        values.extend_from_slice(self.extra);
        values
    }
}

fn variable<'a>(info: &'a ModelInfo, name: &str) -> Result<&'a Variable> {
    info.variables
        .iter()
        .find(|v| v.name == name)
        .with_context(|| format!("{} has no variable {name}", info.identifier))
}

fn type_name(b: BaseType) -> &'static str {
    match b {
        BaseType::Real => "Real",
        BaseType::Integer => "Integer",
        BaseType::Boolean => "Boolean",
        BaseType::String => "String",
    }
}

/// The FMI 2.0 type of a variable as SSP names it (Enumeration is not a base type in fmi2-slave).
fn ssp_type(v: &Variable) -> &'static str {
    match v.kind {
        Kind::Enumeration { .. } => "Enumeration",
        _ => type_name(v.base_type()),
    }
}

/// The connectors of one component: every variable it is wired or exposed by, in table order.
fn connectors(info: &ModelInfo) -> Result<String> {
    let mut used: Vec<&str> = Vec::new();
    for &(a, out, b, inp) in CONNECTIONS {
        if a == info.identifier {
            used.push(out);
        }
        if b == info.identifier {
            used.push(inp);
        }
    }
    used.extend(
        EXTRA_OUTPUTS
            .iter()
            .filter(|e| e.0 == info.identifier)
            .map(|e| e.1),
    );
    let mut xml = String::new();
    for v in info.variables.iter().filter(|v| used.contains(&v.name)) {
        let kind = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            _ => bail!(
                "{}.{} is wired but is neither an input nor an output",
                info.identifier,
                v.name
            ),
        };
        xml.push_str(&format!(
            "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:{}/></ssd:Connector>\n",
            v.name,
            type_name(v.base_type())
        ));
    }
    for name in used {
        variable(info, name)?;
    }
    Ok(xml)
}

/// The `ssv:<Type>` element of `value` for variable `v` of component `component`; refuses a value of
/// another type than the variable's, an item its enumeration does not have, and a variable that is
/// not a parameter.
fn typed_value(component: &str, v: &Variable, value: Value) -> Result<String> {
    let name = v.name;
    if v.causality != Causality::Parameter {
        bail!("{component}.{name} is not a parameter");
    }
    Ok(match (v.kind, value) {
        (Kind::Real { .. }, Value::Real(x)) => format!("<ssv:Real value=\"{x:?}\"/>"),
        (Kind::Integer { .. }, Value::Integer(i)) => format!("<ssv:Integer value=\"{i}\"/>"),
        (Kind::Boolean { .. }, Value::Boolean(b)) => format!("<ssv:Boolean value=\"{b}\"/>"),
        (Kind::String { .. }, Value::String(s)) => {
            format!("<ssv:String value=\"{}\"/>", escape(s))
        }
        (Kind::Enumeration { ty, .. }, Value::Enumeration(item)) => {
            if !ty.items.iter().any(|i| i.name == item) {
                bail!(
                    "{component}.{name}: {} has no item {item} (items: {})",
                    ty.name,
                    ty.item_list()
                );
            }
            format!("<ssv:Enumeration value=\"{}\"/>", escape(item))
        }
        (_, value) => bail!(
            "{component}.{name} has type {}, the parameter set gives {value:?}",
            ssp_type(v)
        ),
    })
}

/// A parameter set to write: its name, its description and its parameters as
/// `(name, ssv:<Type> element)`.
type SetXml<'a> = (&'a str, &'a str, Vec<(String, String)>);

/// `<ssd:ParameterBindings>` holding one inline parameter set per `(name, description, parameters)`
/// with parameters (`name`, `ssv:<Type>` element), indented for an element at `indent` spaces.
fn bindings(sets: &[SetXml], indent: usize) -> String {
    let sets: Vec<_> = sets.iter().filter(|s| !s.2.is_empty()).collect();
    if sets.is_empty() {
        return String::new();
    }
    let pad = |n: usize| " ".repeat(indent + n);
    let mut xml = format!("{}<ssd:ParameterBindings>\n", pad(0));
    for (name, description, parameters) in sets {
        xml.push_str(&format!(
            "{}<ssd:ParameterBinding>\n{}<ssd:ParameterValues>\n{}<ssv:ParameterSet version=\"1.0\" name=\"{}\" description=\"{}\">\n{}<ssv:Parameters>\n",
            pad(2),
            pad(4),
            pad(6),
            escape(name),
            escape(description),
            pad(8)
        ));
        for (p, element) in parameters {
            xml.push_str(&format!(
                "{}<ssv:Parameter name=\"{}\">{element}</ssv:Parameter>\n",
                pad(10),
                escape(p)
            ));
        }
        xml.push_str(&format!(
            "{}</ssv:Parameters>\n{}</ssv:ParameterSet>\n{}</ssd:ParameterValues>\n{}</ssd:ParameterBinding>\n",
            pad(8),
            pad(6),
            pad(4),
            pad(2)
        ));
    }
    xml.push_str(&format!("{}</ssd:ParameterBindings>\n", pad(0)));
    xml
}

/// One value of a set, checked against its variable: where it goes and its `ssv:<Type>` element.
struct BoundValue {
    component: &'static str,
    name: &'static str,
    element: String,
    enumeration: bool,
}

/// Every set with its checked values.
type Bound = Vec<(&'static ParameterSet, Vec<BoundValue>)>;

/// Every set's values, checked against the variable tables; the nominal set's enumerations must
/// be at their start values.
fn bound_values<'a>(find: &dyn Fn(&str) -> Result<&'a ModelInfo>) -> Result<Bound> {
    let mut out = Vec::new();
    for set in SETS {
        let mut values = Vec::new();
        for (component, name, value) in set.values() {
            let v = variable(find(component)?, name)?;
            let element = typed_value(component, v, value)?;
            if let (Kind::Enumeration { ty, start }, Value::Enumeration(item), "nominal") =
                (v.kind, value, set.name)
            {
                let start = start.and_then(|s| ty.item(s)).map(|i| i.name);
                if start != Some(item) {
                    bail!(
                        "the nominal set binds the Enumeration {component}.{name} to {item}, not its start \
                         value {start:?}: libcosim and Ecos cannot set Enumeration variables and would run \
                         another system"
                    );
                }
            }
            values.push(BoundValue {
                component,
                name,
                element,
                enumeration: matches!(v.kind, Kind::Enumeration { .. }),
            });
        }
        out.push((set, values));
    }
    Ok(out)
}

/// The component bindings of `component`: the non-Enumeration values of every set.
fn component_bindings(bound: &Bound, component: &str) -> String {
    let sets: Vec<_> = bound
        .iter()
        .map(|(set, values)| {
            let parameters = values
                .iter()
                .filter(|v| v.component == component && !v.enumeration)
                .map(|v| (v.name.to_owned(), v.element.clone()))
                .collect();
            (set.name, set.description, parameters)
        })
        .collect();
    bindings(&sets, 8)
}

/// The system bindings: the Enumeration values of every set, by hierarchical name.
fn system_bindings(bound: &Bound) -> String {
    let sets: Vec<_> = bound
        .iter()
        .map(|(set, values)| {
            let parameters = values
                .iter()
                .filter(|v| v.enumeration)
                .map(|v| (format!("{}.{}", v.component, v.name), v.element.clone()))
                .collect();
            (set.name, set.description, parameters)
        })
        .collect();
    bindings(&sets, 4)
}

/// `SystemStructure.ssd` for the FMUs of `models` (each packed as `resources/<identifier>.fmu`).
pub fn system_structure(models: &[&ModelInfo], tool_version: &str) -> Result<String> {
    let find = |id: &str| {
        models
            .iter()
            .find(|m| m.identifier == id)
            .with_context(|| format!("the system needs {id}.fmu"))
    };
    for &(a, out, b, inp) in CONNECTIONS {
        let (o, i) = (variable(find(a)?, out)?, variable(find(b)?, inp)?);
        if o.causality != Causality::Output
            || i.causality != Causality::Input
            || o.base_type() != i.base_type()
        {
            bail!("{a}.{out} -> {b}.{inp} does not join an output to an input of the same type");
        }
    }
    let bound = bound_values(&|id| find(id).copied())?;
    let mut elements = String::new();
    for m in models {
        elements.push_str(&format!(
            "      <ssd:Component name=\"{id}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n        \
             <ssd:Connectors>\n{}        </ssd:Connectors>\n{}      </ssd:Component>\n",
            connectors(m)?,
            component_bindings(&bound, m.identifier),
            id = m.identifier
        ));
    }
    let system_bindings = system_bindings(&bound);
    let set_names: Vec<_> = SETS.iter().map(|s| s.name).collect();
    let set_names = set_names.join(", ");
    let connections: String = CONNECTIONS
        .iter()
        .map(|(a, out, b, inp)| {
            format!(
                "      <ssd:Connection startElement=\"{a}\" startConnector=\"{out}\" endElement=\"{b}\" endConnector=\"{inp}\"/>\n"
            )
        })
        .collect();
    Ok(format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="SeatSuspension" generationTool="mr-seat-fmu export {tool_version}">
  <ssd:System name="SeatSuspension" description="Semi-active MR tractor seat in closed loop: SeatCab plant (Eq. 1), SeatController (ADRC + inverse model), MRDamper (Eq. 4); nominal scenario ISO 8608 class D, 1 m/s, seed 0, 60 s; parameter sets {set_names}">
{system_bindings}    <ssd:Elements>
{elements}    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="60.0"/>
</ssd:SystemStructureDescription>
"#
    ))
}

/// The SSP archive: `SystemStructure.ssd` and each FMU under `resources/`.
pub fn entries(models: &[&ModelInfo], fmus: Vec<Entry>, tool_version: &str) -> Result<Vec<Entry>> {
    let mut files = vec![Entry {
        path: "SystemStructure.ssd".into(),
        bytes: system_structure(models, tool_version)?.into_bytes(),
    }];
    files.extend(fmus.into_iter().map(|f| Entry {
        path: format!("resources/{}", f.path),
        bytes: f.bytes,
    }));
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn infos() -> Vec<&'static ModelInfo> {
        mr_seat_fmu::MODELS.iter().map(|e| (e.info)()).collect()
    }

    #[test]
    fn wires_every_fmu() {
        let ssd = system_structure(&infos(), "test").unwrap();
        for (a, out, b, inp) in CONNECTIONS {
            assert!(ssd.contains(&format!("startElement=\"{a}\" startConnector=\"{out}\" endElement=\"{b}\" endConnector=\"{inp}\"")));
        }
        assert!(
            ssd.contains("<ssv:Parameter name=\"road_generator\"><ssv:Boolean value=\"true\"/>")
        );
    }

    /// The part of `ssd` from `start` to the next `end`.
    fn between<'a>(ssd: &'a str, start: &str, end: &str) -> &'a str {
        let from = ssd.find(start).unwrap();
        &ssd[from..from + ssd[from..].find(end).unwrap()]
    }

    #[test]
    fn binds_each_value_as_its_own_type() {
        let ssd = system_structure(&infos(), "test").unwrap();
        let cab = between(&ssd, "<ssd:Component name=\"SeatCab\"", "</ssd:Component>");
        for set in SETS {
            assert!(
                cab.contains(&format!("name=\"{}\"", set.name)),
                "{}",
                set.name
            );
        }
        assert_eq!(cab.matches("<ssd:ParameterBinding>").count(), SETS.len());
        assert!(cab.contains("<ssv:Parameter name=\"road_seed\"><ssv:Integer value=\"0\"/>"));
        assert!(cab.contains("<ssv:Parameter name=\"road_speed\"><ssv:Real value=\"1.0\"/>"));
        // No Enumeration in a component's binding (libcosim and Ecos stop there), none as Integer.
        assert!(!ssd.contains("road_class\"><ssv:Integer"));
        let elements = between(&ssd, "<ssd:Elements>", "</ssd:Elements>");
        assert!(!elements.contains("ssv:Enumeration"));
        let system = between(&ssd, "<ssd:System ", "<ssd:Elements>");
        assert!(
            system.contains(
                "<ssv:Parameter name=\"SeatCab.road_class\"><ssv:Enumeration value=\"D\"/>"
            )
        );
        let paper = between(system, "name=\"paper\"", "</ssv:ParameterSet>");
        assert!(paper.contains(
            "<ssv:Parameter name=\"SeatController.preset\"><ssv:Enumeration value=\"paper\"/>"
        ));
        assert!(paper.contains(
            "<ssv:Parameter name=\"SeatController.strategy\"><ssv:Enumeration value=\"adrc_icsa_anfis\"/>"
        ));
        let nominal = between(system, "name=\"nominal\"", "</ssv:ParameterSet>");
        assert!(!nominal.contains("SeatController."));
        // `tuned` is the last system binding: applying every binding in order gives the default.
        assert!(system.rfind("name=\"tuned\"") > system.rfind("name=\"paper\""));
    }

    #[test]
    fn refuses_a_value_of_another_type_or_item() {
        let infos = infos();
        let cab = infos.iter().find(|m| m.identifier == "SeatCab").unwrap();
        let class = variable(cab, "road_class").unwrap();
        let e = typed_value("SeatCab", class, Value::Integer(4)).unwrap_err();
        assert!(e.to_string().contains("has type Enumeration"), "{e}");
        let e = typed_value("SeatCab", class, Value::Enumeration("Z")).unwrap_err();
        assert!(e.to_string().contains("no item Z"), "{e}");
        let speed = variable(cab, "road_speed").unwrap();
        assert!(typed_value("SeatCab", speed, Value::Integer(1)).is_err());
        let output = variable(cab, "driver_acceleration").unwrap();
        let e = typed_value("SeatCab", output, Value::Real(0.0)).unwrap_err();
        assert!(e.to_string().contains("not a parameter"), "{e}");
    }

    #[test]
    fn refuses_a_missing_fmu() {
        let without_plant: Vec<_> = infos()
            .into_iter()
            .filter(|m| m.identifier != "SeatCab")
            .collect();
        let e = system_structure(&without_plant, "test").unwrap_err();
        assert!(e.to_string().contains("SeatCab.fmu"), "{e}");
    }
}
