//! `SeatSuspension.ssp` (SSP 1.0): the plant, the controller and the damper wired in closed loop,
//! with the nominal scenario's parameter values. Every connector and parameter is checked against
//! the variable table of its FMU, so the system cannot name a variable that does not exist.

use anyhow::{Context, Result, bail};
use fmi2_slave::{BaseType, Causality, ModelInfo, Variable};

use crate::Entry;

/// A start value of the nominal scenario.
#[derive(Clone, Copy)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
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
/// the controller at its defaults (its `strategy` is not set: libcosim ignores Enumeration
/// variables, so every engine runs the default), the damper of Table 1.
/// The road runs 1 s longer than the experiment for masters whose summed time overshoots the stop
/// time by a step (fmpy's `simulate_ssp`); at 1 m/s its first 60 s are those of a 60 s road.
pub const NOMINAL: &[(&str, &str, Value)] = &[
    ("SeatCab", "road_generator", Value::Boolean(true)),
    ("SeatCab", "road_class", Value::Integer(4)),
    ("SeatCab", "road_speed", Value::Real(1.0)),
    ("SeatCab", "road_seed", Value::Integer(0)),
    ("SeatCab", "road_duration", Value::Real(61.0)),
    ("SeatCab", "road_rate", Value::Real(1000.0)),
];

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

fn parameters(info: &ModelInfo) -> Result<String> {
    let mut xml = String::new();
    for &(_, name, value) in NOMINAL.iter().filter(|p| p.0 == info.identifier) {
        let v = variable(info, name)?;
        if v.causality != Causality::Parameter {
            bail!("{}.{name} is not a parameter", info.identifier);
        }
        let element = match (v.base_type(), value) {
            (BaseType::Real, Value::Real(x)) => format!("<ssv:Real value=\"{x:?}\"/>"),
            (BaseType::Integer, Value::Integer(i)) => format!("<ssv:Integer value=\"{i}\"/>"),
            (BaseType::Boolean, Value::Boolean(b)) => format!("<ssv:Boolean value=\"{b}\"/>"),
            (b, _) => bail!(
                "{}.{name} is a {}, the scenario gives another type",
                info.identifier,
                type_name(b)
            ),
        };
        xml.push_str(&format!(
            "                  <ssv:Parameter name=\"{name}\">{element}</ssv:Parameter>\n"
        ));
    }
    if xml.is_empty() {
        return Ok(xml);
    }
    Ok(format!(
        "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n              \
         <ssv:ParameterSet version=\"1.0\" name=\"nominal\">\n                <ssv:Parameters>\n{xml}                \
         </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          \
         </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n"
    ))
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
    let mut elements = String::new();
    for m in models {
        elements.push_str(&format!(
            "      <ssd:Component name=\"{id}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n        \
             <ssd:Connectors>\n{}        </ssd:Connectors>\n{}      </ssd:Component>\n",
            connectors(m)?,
            parameters(m)?,
            id = m.identifier
        ));
    }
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
  <ssd:System name="SeatSuspension" description="Semi-active MR tractor seat in closed loop: SeatCab plant (Eq. 1), SeatController (ADRC + inverse model), MRDamper (Eq. 4); nominal scenario ISO 8608 class D, 1 m/s, seed 0, 60 s">
    <ssd:Elements>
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
