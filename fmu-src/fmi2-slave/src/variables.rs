//! The variable table: the one description of a model's interface from which the
//! modelDescription.xml, the value-reference dispatch and the documentation are all generated.

/// FMI 2.0 causality (standard §2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The four FMI 2.0 base types; the value reference of a variable indexes the storage of its type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl BaseType {
    pub const ALL: [BaseType; 4] = [
        BaseType::Real,
        BaseType::Integer,
        BaseType::Boolean,
        BaseType::String,
    ];
}

/// A typed start value together with the type's attributes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Real {
        start: Option<f64>,
        unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
        nominal: Option<f64>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<&'static str>,
    },
    /// An FMI 2 Enumeration: stored as an Integer, its values are the items of `ty`.
    Enumeration {
        ty: &'static SimpleType,
        start: Option<i32>,
    },
}

/// One item of an enumeration type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Item {
    pub name: &'static str,
    pub value: i32,
    pub description: &'static str,
}

impl Item {
    pub const fn new(name: &'static str, value: i32, description: &'static str) -> Self {
        Item {
            name,
            value,
            description,
        }
    }
}

/// A `<SimpleType>` of `<TypeDefinitions>` holding an `<Enumeration>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SimpleType {
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [Item],
}

impl SimpleType {
    /// The item with this value.
    pub fn item(&self, value: i32) -> Option<&'static Item> {
        self.items.iter().find(|i| i.value == value)
    }

    /// The item names with their values, for messages: `a (0), b (1)`.
    pub fn item_list(&self) -> String {
        let names: Vec<String> = self
            .items
            .iter()
            .map(|i| format!("{} ({})", i.name, i.value))
            .collect();
        names.join(", ")
    }

    fn check(&self) -> Result<(), String> {
        if self.items.is_empty() {
            return Err(format!("enumeration type '{}' has no items", self.name));
        }
        for (k, i) in self.items.iter().enumerate() {
            if let Some(j) = self.items[..k]
                .iter()
                .find(|j| j.name == i.name || j.value == i.value)
            {
                return Err(format!(
                    "enumeration type '{}': items '{}' ({}) and '{}' ({}) share a name or a value",
                    self.name, j.name, j.value, i.name, i.value
                ));
            }
        }
        Ok(())
    }
}

impl Kind {
    pub const fn base_type(&self) -> BaseType {
        match self {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer { .. } => BaseType::Integer,
            Kind::Boolean { .. } => BaseType::Boolean,
            Kind::String { .. } => BaseType::String,
            Kind::Enumeration { .. } => BaseType::Integer,
        }
    }
}

/// One scalar variable. Built with the `const` constructors below so tables are `static`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    /// Value reference: the index of this variable in the storage of its base type.
    pub vr: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub kind: Kind,
    /// For outputs: names of the inputs this output depends on directly (ModelStructure).
    pub depends_on: &'static [&'static str],
    /// A Real input the model itself copes with when it is NaN or infinite (e.g. a failed sensor);
    /// otherwise the runtime refuses such a value.
    pub non_finite_ok: bool,
}

impl Variable {
    const fn new(name: &'static str, vr: u32, kind: Kind) -> Self {
        Variable {
            name,
            vr,
            description: "",
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            kind,
            depends_on: &[],
            non_finite_ok: false,
        }
    }
    pub const fn real(name: &'static str, vr: u32) -> Self {
        Self::new(
            name,
            vr,
            Kind::Real {
                start: None,
                unit: None,
                min: None,
                max: None,
                nominal: None,
            },
        )
    }
    pub const fn integer(name: &'static str, vr: u32) -> Self {
        let mut v = Self::new(
            name,
            vr,
            Kind::Integer {
                start: None,
                min: None,
                max: None,
            },
        );
        v.variability = Variability::Discrete;
        v
    }
    /// An enumeration of type `ty`, stored with the Integer variables (value references shared with them).
    pub const fn enumeration(name: &'static str, vr: u32, ty: &'static SimpleType) -> Self {
        let mut v = Self::new(name, vr, Kind::Enumeration { ty, start: None });
        v.variability = Variability::Discrete;
        v
    }
    pub const fn boolean(name: &'static str, vr: u32) -> Self {
        let mut v = Self::new(name, vr, Kind::Boolean { start: None });
        v.variability = Variability::Discrete;
        v
    }
    pub const fn string(name: &'static str, vr: u32) -> Self {
        let mut v = Self::new(name, vr, Kind::String { start: None });
        v.variability = Variability::Discrete;
        v
    }
    #[must_use]
    pub const fn describe(mut self, d: &'static str) -> Self {
        self.description = d;
        self
    }
    /// An input (continuous for Real, discrete otherwise).
    #[must_use]
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self
    }
    /// An output computed by the model; `deps` are the inputs it depends on directly.
    #[must_use]
    pub const fn output(mut self, deps: &'static [&'static str]) -> Self {
        self.causality = Causality::Output;
        self.initial = Some(Initial::Calculated);
        self.depends_on = deps;
        self
    }
    /// A parameter that may only change before initialisation ends.
    #[must_use]
    pub const fn fixed_parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self
    }
    /// A parameter that may also change between communication steps.
    #[must_use]
    pub const fn tunable_parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self.initial = Some(Initial::Exact);
        self
    }
    /// A value the model computes from the parameters at initialisation (readable, not writable).
    #[must_use]
    pub const fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self
    }
    /// Let NaN/Inf through to the model (which must handle them, e.g. hold its last estimate).
    #[must_use]
    pub const fn accept_non_finite(mut self) -> Self {
        self.non_finite_ok = true;
        self
    }
    #[must_use]
    pub const fn start_real(mut self, s: f64) -> Self {
        if let Kind::Real { start, .. } = &mut self.kind {
            *start = Some(s);
        }
        self
    }
    #[must_use]
    pub const fn unit(mut self, u: &'static str) -> Self {
        if let Kind::Real { unit, .. } = &mut self.kind {
            *unit = Some(u);
        }
        self
    }
    #[must_use]
    pub const fn min_real(mut self, m: f64) -> Self {
        if let Kind::Real { min, .. } = &mut self.kind {
            *min = Some(m);
        }
        self
    }
    #[must_use]
    pub const fn max_real(mut self, m: f64) -> Self {
        if let Kind::Real { max, .. } = &mut self.kind {
            *max = Some(m);
        }
        self
    }
    #[must_use]
    pub const fn nominal(mut self, n: f64) -> Self {
        if let Kind::Real { nominal, .. } = &mut self.kind {
            *nominal = Some(n);
        }
        self
    }
    /// The start value of an Integer or Enumeration variable.
    #[must_use]
    pub const fn start_integer(mut self, s: i32) -> Self {
        if let Kind::Integer { start, .. } | Kind::Enumeration { start, .. } = &mut self.kind {
            *start = Some(s);
        }
        self
    }
    #[must_use]
    pub const fn range_integer(mut self, lo: i32, hi: i32) -> Self {
        if let Kind::Integer { min, max, .. } = &mut self.kind {
            *min = Some(lo);
            *max = Some(hi);
        }
        self
    }
    #[must_use]
    pub const fn start_boolean(mut self, s: bool) -> Self {
        if let Kind::Boolean { start } = &mut self.kind {
            *start = Some(s);
        }
        self
    }
    #[must_use]
    pub const fn start_string(mut self, s: &'static str) -> Self {
        if let Kind::String { start } = &mut self.kind {
            *start = Some(s);
        }
        self
    }
    pub const fn base_type(&self) -> BaseType {
        self.kind.base_type()
    }
}

/// A unit of `<UnitDefinitions>`: exponents of the SI base units, `value_SI = factor·value + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    /// Exponent of the radian (FMI 2's `rad` attribute; e.g. 1 for rad/s).
    pub rad: i32,
    pub factor: f64,
}

impl Unit {
    pub const fn si(name: &'static str, kg: i32, m: i32, s: i32, a: i32) -> Self {
        Unit {
            name,
            kg,
            m,
            s,
            a,
            rad: 0,
            factor: 1.0,
        }
    }
    /// With the radian exponent `e` (`Unit::si("rad/s", 0, 0, -1, 0).rad(1)`).
    #[must_use]
    pub const fn rad(mut self, e: i32) -> Self {
        self.rad = e;
        self
    }
    #[must_use]
    pub const fn scaled(mut self, factor: f64) -> Self {
        self.factor = factor;
        self
    }
}

/// A log category of `<LogCategories>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

/// Everything the runtime, the XML writer and the documentation need to know about a model.
#[derive(Debug)]
pub struct ModelInfo {
    /// Model name and modelIdentifier (the file stem of the FMU and of its shared library).
    pub identifier: &'static str,
    pub description: &'static str,
    /// Model version; part of the GUID.
    pub version: &'static str,
    pub variables: &'static [Variable],
    pub units: &'static [Unit],
    pub default_experiment: DefaultExperiment,
    /// Extra documentation (HTML fragment) for documentation/index.html: equations, usage.
    pub documentation_html: &'static str,
    /// Files the model reads from the FMU's `resources/` folder (the packer supplies them).
    pub resources: &'static [&'static str],
}

impl ModelInfo {
    pub fn find(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The enumeration types the variables use, each once, in order of first use (`<TypeDefinitions>`).
    pub fn types(&self) -> Vec<&'static SimpleType> {
        let mut types: Vec<&'static SimpleType> = Vec::new();
        for v in self.variables {
            if let Kind::Enumeration { ty, .. } = v.kind
                && !types.iter().any(|t| t.name == ty.name)
            {
                types.push(ty);
            }
        }
        types
    }

    /// Number of variables of a base type (= 1 + the largest value reference of that type).
    pub fn count(&self, t: BaseType) -> usize {
        self.variables.iter().filter(|v| v.base_type() == t).count()
    }

    /// Checks the table against the rules of the standard that the runtime relies on: value references
    /// contiguous from 0 per type, unique names, start values where required and within bounds, declared
    /// units, legal causality/variability/initial combinations, dependencies naming inputs.
    pub fn check(&self) -> Result<(), String> {
        let id = self.identifier;
        for t in BaseType::ALL {
            let mut vrs: Vec<u32> = self
                .variables
                .iter()
                .filter(|v| v.base_type() == t)
                .map(|v| v.vr)
                .collect();
            vrs.sort_unstable();
            if vrs.iter().enumerate().any(|(i, &vr)| vr as usize != i) {
                return Err(format!(
                    "{id}: value references of {t:?} variables must be 0..n without gaps: {vrs:?}"
                ));
            }
        }
        for t in self.types() {
            let clash = self.variables.iter().any(
                |v| matches!(v.kind, Kind::Enumeration { ty, .. } if ty.name == t.name && ty != t),
            );
            if clash {
                return Err(format!(
                    "{id}: two different enumeration types are named '{}'",
                    t.name
                ));
            }
        }
        for (i, v) in self.variables.iter().enumerate() {
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(format!("{id}: duplicate variable name '{}'", v.name));
            }
            if v.description.is_empty() {
                return Err(format!("{id}: variable '{}' has no description", v.name));
            }
            check_combination(v).map_err(|e| format!("{id}: variable '{}': {e}", v.name))?;
            if let Kind::Real {
                start,
                unit,
                min,
                max,
                ..
            } = v.kind
            {
                if let Some(u) = unit
                    && !self.units.iter().any(|d| d.name == u)
                {
                    return Err(format!("{id}: '{}' uses undeclared unit '{u}'", v.name));
                }
                if let (Some(s), Some(lo)) = (start, min)
                    && s < lo
                {
                    return Err(format!("{id}: start of '{}' below its min", v.name));
                }
                if let (Some(s), Some(hi)) = (start, max)
                    && s > hi
                {
                    return Err(format!("{id}: start of '{}' above its max", v.name));
                }
            }
            if let Kind::Enumeration { ty, start } = v.kind {
                ty.check()
                    .map_err(|e| format!("{id}: variable '{}': {e}", v.name))?;
                if let Some(s) = start
                    && ty.item(s).is_none()
                {
                    return Err(format!(
                        "{id}: start {s} of '{}' is not an item of {}: {}",
                        v.name,
                        ty.name,
                        ty.item_list()
                    ));
                }
            }
            for d in v.depends_on {
                match self.find(d) {
                    Some(dep) if dep.causality == Causality::Input => {}
                    _ => {
                        return Err(format!(
                            "{id}: output '{}' depends on '{d}', which is not an input",
                            v.name
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

fn has_start(k: &Kind) -> bool {
    match k {
        Kind::Real { start, .. } => start.is_some(),
        Kind::Integer { start, .. } => start.is_some(),
        Kind::Boolean { start } => start.is_some(),
        Kind::String { start } => start.is_some(),
        Kind::Enumeration { start, .. } => start.is_some(),
    }
}

/// The combinations of FMI 2.0 Table "causality × variability" and the `initial` rules.
fn check_combination(v: &Variable) -> Result<(), String> {
    use Causality as C;
    use Variability as V;
    let start = has_start(&v.kind);
    if v.base_type() != BaseType::Real && v.variability == V::Continuous {
        return Err("only Real variables may be continuous".into());
    }
    match v.causality {
        C::Parameter => {
            if !matches!(v.variability, V::Fixed | V::Tunable) {
                return Err("a parameter must be fixed or tunable".into());
            }
            if v.initial != Some(Initial::Exact) || !start {
                return Err("a parameter needs initial=exact and a start value".into());
            }
        }
        C::CalculatedParameter => {
            if !matches!(v.variability, V::Fixed | V::Tunable) {
                return Err("a calculated parameter must be fixed or tunable".into());
            }
        }
        C::Input => {
            if !matches!(v.variability, V::Discrete | V::Continuous) || !start {
                return Err("an input must be discrete/continuous with a start value".into());
            }
            if v.initial.is_some() {
                return Err("an input must not have an initial attribute".into());
            }
        }
        C::Output | C::Local => {
            if v.variability == V::Constant || v.variability == V::Fixed {
                return Err("outputs and locals here must be discrete or continuous".into());
            }
            if v.initial == Some(Initial::Calculated) && start {
                return Err("initial=calculated must not have a start value".into());
            }
        }
    }
    if v.causality != C::Output && !v.depends_on.is_empty() {
        return Err("only outputs have dependencies".into());
    }
    Ok(())
}
