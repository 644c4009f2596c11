//! The plug-in interface: what a model provides to be served as an FMI 2.0 Co-Simulation slave.

use serde::{Serialize, de::DeserializeOwned};
use std::path::PathBuf;

use crate::variables::{BaseType, Kind, ModelInfo};

/// The current values of all variables, indexed by value reference within each base type. Which of
/// them the importer wrote is not kept: a model's behaviour depends on values alone (a parameter's
/// start value is its value when nobody writes it).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<String>,
}

impl Values {
    /// The start values of the table (variables without a start value begin at zero / false / "").
    pub fn start(info: &ModelInfo) -> Self {
        let mut v = Values {
            real: vec![0.0; info.count(BaseType::Real)],
            integer: vec![0; info.count(BaseType::Integer)],
            boolean: vec![false; info.count(BaseType::Boolean)],
            string: vec![String::new(); info.count(BaseType::String)],
        };
        for var in info.variables {
            let i = var.vr as usize;
            match var.kind {
                Kind::Real { start, .. } => v.real[i] = start.unwrap_or(0.0),
                Kind::Integer { start, .. } | Kind::Enumeration { start, .. } => {
                    v.integer[i] = start.unwrap_or(0);
                }
                Kind::Boolean { start } => v.boolean[i] = start.unwrap_or(false),
                Kind::String { start } => v.string[i] = start.unwrap_or("").to_owned(),
            }
        }
        v
    }

    /// The number of variables of type `t` these values hold.
    pub(crate) fn len(&self, t: BaseType) -> usize {
        match t {
            BaseType::Real => self.real.len(),
            BaseType::Integer => self.integer.len(),
            BaseType::Boolean => self.boolean.len(),
            BaseType::String => self.string.len(),
        }
    }
}

/// What `fmi2SetupExperiment` said.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Experiment {
    pub tolerance: Option<f64>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// What the importer told `fmi2Instantiate` beyond the name.
#[derive(Clone, Debug)]
pub struct InstanceContext {
    pub instance_name: String,
    /// The FMU's `resources/` folder, when the importer passed a `file:` URI to an existing folder.
    pub resource_dir: Option<PathBuf>,
}

/// A message channel back to the importer's logger.
pub trait Log {
    /// Logged with status fmi2Warning in category `logStatusWarning` (always shown).
    fn warning(&mut self, message: &str);
    /// Logged with status fmi2OK in category `logEvents`, only when the importer enabled it.
    fn event(&mut self, message: &str);
}

/// Why a model refused its values (instantiation, initialisation, a tunable change, a restored
/// state): the runtime logs it with `fmi2Error`.
#[derive(Clone, Debug, PartialEq)]
pub enum ConfigError {
    /// The value of one FMU variable (its name as in the modelDescription.xml) is refused.
    Variable { variable: String, message: String },
    /// Anything not tied to a single variable; the message names the variables involved.
    General(String),
}

impl ConfigError {
    pub fn variable(variable: impl Into<String>, message: impl Into<String>) -> Self {
        ConfigError::Variable {
            variable: variable.into(),
            message: message.into(),
        }
    }

    pub fn general(message: impl Into<String>) -> Self {
        ConfigError::General(message.into())
    }

    /// The FMU variable the error is about, if it is about one.
    pub fn variable_name(&self) -> Option<&str> {
        match self {
            ConfigError::Variable { variable, .. } => Some(variable),
            ConfigError::General(_) => None,
        }
    }
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ConfigError::Variable { variable, message } => write!(f, "'{variable}': {message}"),
            ConfigError::General(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ConfigError {}

impl From<String> for ConfigError {
    fn from(m: String) -> Self {
        ConfigError::General(m)
    }
}

impl From<&str> for ConfigError {
    fn from(m: &str) -> Self {
        ConfigError::General(m.to_owned())
    }
}

/// How a model-level failure is reported.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// The step could not be completed; the model's state is unchanged (→ fmi2Discard).
    Discard(String),
    /// The instance cannot continue without a reset or a restored FMU state (→ fmi2Error).
    Error(String),
}

impl ModelError {
    pub fn message(&self) -> &str {
        match self {
            ModelError::Discard(m) | ModelError::Error(m) => m,
        }
    }
}

/// Whether a successful call had something to warn about (→ fmi2Warning).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Ok,
    Warning,
}

/// A model served by the runtime. The runtime owns the variable values and the state machine; the
/// model owns its internal state and its equations, and knows nothing of the C ABI.
pub trait Model: Send + Sized + 'static {
    /// Everything needed to restart bit-exactly from a saved FMU state (besides the variable values).
    type State: Clone + Serialize + DeserializeOwned + Send + 'static;

    fn info() -> &'static ModelInfo;

    /// Called by `fmi2Instantiate` with the start values; load resources here.
    fn instantiate(ctx: &InstanceContext, values: &Values) -> Result<Self, ConfigError>;

    /// (Re)configure from the current values when initialisation ends (and when initial outputs are
    /// read during initialisation), and write the calculated parameters. Cross-checks of parameters
    /// belong here; the error names the variable.
    fn initialize(
        &mut self,
        values: &mut Values,
        experiment: &Experiment,
        log: &mut dyn Log,
    ) -> Result<(), ConfigError>;

    /// Tunable parameters changed between steps. On error the model must be unchanged.
    fn parameters_changed(&mut self, values: &Values) -> Result<(), ConfigError>;

    /// Write the outputs for the present state and inputs (direct feedthrough). An error fails the
    /// `fmi2Get…` call that asked for them; a warning is logged and returned with it.
    fn compute_outputs(
        &mut self,
        values: &mut Values,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError>;

    /// Advance from `t` to `t + h` with the inputs in `values`, then write the outputs at `t + h`.
    /// On error the model's state must be unchanged.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError>;

    fn state(&self) -> Self::State;
    fn set_state(&mut self, state: Self::State, values: &Values) -> Result<(), ConfigError>;
}
