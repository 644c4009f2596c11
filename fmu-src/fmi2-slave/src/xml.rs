//! The modelDescription.xml, generated from the variable table (FMI 2.0, Co-Simulation only).

use std::fmt::Write;

use crate::logger::CATEGORIES;
use crate::variables::{Causality, Initial, Kind, ModelInfo, Variability};

/// Escape text for an XML attribute value.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            c => out.push(c),
        }
    }
    out
}

/// A real number as xs:double (shortest text that reads back to the same f64).
pub fn real(x: f64) -> String {
    if x != 0.0 && (x.abs() < 1e-4 || x.abs() >= 1e15) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The complete modelDescription.xml of `info`. Deterministic: no time stamp.
pub fn model_description(info: &ModelInfo, tool_version: &str) -> String {
    write(info, &crate::guid::of(info), tool_version)
}

/// The modelDescription.xml with the given GUID and generationTool version.
pub(crate) fn write(info: &ModelInfo, guid: &str, tool_version: &str) -> String {
    let mut x = String::new();
    let id = info.identifier;
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{}" author="mr-seat-fmu developers" version="{}" generationTool="mr-seat-fmu export {tool_version}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        escape(info.description),
        escape(info.version)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{id}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    unit_definitions(&mut x, info);
    type_definitions(&mut x, info);
    log_categories(&mut x);
    default_experiment(&mut x, info);
    model_variables(&mut x, info);
    model_structure(&mut x, info);
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

fn unit_definitions(x: &mut String, info: &ModelInfo) {
    if info.units.is_empty() {
        return;
    }
    let _ = writeln!(x, "  <UnitDefinitions>");
    for u in info.units {
        let mut base = String::new();
        for (name, e) in [
            ("kg", u.kg),
            ("m", u.m),
            ("s", u.s),
            ("A", u.a),
            ("rad", u.rad),
        ] {
            if e != 0 {
                let _ = write!(base, r#" {name}="{e}""#);
            }
        }
        if u.factor != 1.0 {
            let _ = write!(base, r#" factor="{}""#, real(u.factor));
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#,
            escape(u.name)
        );
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
}

fn type_definitions(x: &mut String, info: &ModelInfo) {
    let types = info.types();
    if types.is_empty() {
        return;
    }
    let _ = writeln!(x, "  <TypeDefinitions>");
    for t in types {
        let _ = writeln!(
            x,
            r#"    <SimpleType name="{}" description="{}">"#,
            escape(t.name),
            escape(t.description)
        );
        let _ = writeln!(x, "      <Enumeration>");
        for i in t.items {
            let _ = writeln!(
                x,
                r#"        <Item name="{}" value="{}" description="{}"/>"#,
                escape(i.name),
                i.value,
                escape(i.description)
            );
        }
        let _ = writeln!(x, "      </Enumeration>");
        let _ = writeln!(x, "    </SimpleType>");
    }
    let _ = writeln!(x, "  </TypeDefinitions>");
}

fn log_categories(x: &mut String) {
    let _ = writeln!(x, "  <LogCategories>");
    for c in CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{}" description="{}"/>"#,
            c.name,
            escape(c.description)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
}

fn default_experiment(x: &mut String, info: &ModelInfo) {
    let e = &info.default_experiment;
    let tol = e
        .tolerance
        .map(|t| format!(r#" tolerance="{}""#, real(t)))
        .unwrap_or_default();
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"{tol}/>"#,
        real(e.start_time),
        real(e.stop_time),
        real(e.step_size)
    );
}

fn model_variables(x: &mut String, info: &ModelInfo) {
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in info.variables.iter().enumerate() {
        let _ = writeln!(x, "    <!-- {} -->", i + 1);
        let init = v
            .initial
            .map(|i| format!(r#" initial="{}""#, initial(i)))
            .unwrap_or_default();
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{init}>"#,
            escape(v.name),
            v.vr,
            escape(v.description),
            causality(v.causality),
            variability(v.variability)
        );
        let _ = writeln!(x, "      {}", type_element(&v.kind));
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
}

/// The `<Real .../>` (or Integer, …) element of a variable: its start value and attributes.
fn type_element(kind: &Kind) -> String {
    match *kind {
        Kind::Real {
            start,
            unit,
            min,
            max,
            nominal,
        } => {
            let mut a = String::new();
            if let Some(s) = start {
                let _ = write!(a, r#" start="{}""#, real(s));
            }
            if let Some(u) = unit {
                let _ = write!(a, r#" unit="{}""#, escape(u));
            }
            if let Some(m) = min {
                let _ = write!(a, r#" min="{}""#, real(m));
            }
            if let Some(m) = max {
                let _ = write!(a, r#" max="{}""#, real(m));
            }
            if let Some(n) = nominal {
                let _ = write!(a, r#" nominal="{}""#, real(n));
            }
            format!("<Real{a}/>")
        }
        Kind::Integer { start, min, max } => {
            let mut a = String::new();
            if let Some(s) = start {
                let _ = write!(a, r#" start="{s}""#);
            }
            if let Some(m) = min {
                let _ = write!(a, r#" min="{m}""#);
            }
            if let Some(m) = max {
                let _ = write!(a, r#" max="{m}""#);
            }
            format!("<Integer{a}/>")
        }
        Kind::Enumeration { ty, start } => {
            let s = start
                .map(|s| format!(r#" start="{s}""#))
                .unwrap_or_default();
            format!(r#"<Enumeration declaredType="{}"{s}/>"#, escape(ty.name))
        }
        Kind::Boolean { start } => match start {
            Some(s) => format!(r#"<Boolean start="{s}"/>"#),
            None => "<Boolean/>".into(),
        },
        Kind::String { start } => match start {
            Some(s) => format!(r#"<String start="{}"/>"#, escape(s)),
            None => "<String/>".into(),
        },
    }
}

fn model_structure(x: &mut String, info: &ModelInfo) {
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<usize> = (0..info.variables.len())
        .filter(|&i| info.variables[i].causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(x, "    <Outputs>");
        for &i in &outputs {
            let mut deps: Vec<usize> = info.variables[i]
                .depends_on
                .iter()
                .map(|d| {
                    1 + info
                        .variables
                        .iter()
                        .position(|v| v.name == *d)
                        .expect("dependencies name variables (checked by ModelInfo::check)")
                })
                .collect();
            deps.sort_unstable();
            let deps: Vec<String> = deps.iter().map(ToString::to_string).collect();
            // An empty list is written as dependencies="": the output depends on no input.
            let _ = writeln!(
                x,
                r#"      <Unknown index="{}" dependencies="{}"/>"#,
                i + 1,
                deps.join(" ")
            );
        }
        let _ = writeln!(x, "    </Outputs>");
    }
    // The outputs and the calculated parameters (initial = calculated), without a dependency
    // list: they may depend on every known (parameters too).
    let initial: Vec<usize> = (0..info.variables.len())
        .filter(|&i| {
            let v = &info.variables[i];
            v.causality == Causality::Output
                || (v.causality == Causality::CalculatedParameter
                    && v.initial == Some(Initial::Calculated))
        })
        .collect();
    if !initial.is_empty() {
        let _ = writeln!(x, "    <InitialUnknowns>");
        for &i in &initial {
            let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, i + 1);
        }
        let _ = writeln!(x, "    </InitialUnknowns>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
}
