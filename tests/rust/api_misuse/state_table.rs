//! The FMI 2.0 Co-Simulation state table the matrix checks every call against.

use super::*;

/// The state table of FMI 2.0.2 §4.2.4 "State Machine of Calling Sequence from Master to Slave"
/// (p. 108), Co-Simulation: `x` where the function may be called. Columns: instantiated,
/// initializationMode, stepComplete, stepFailed, terminated, error (stepInProgress,
/// stepCanceled and fatal are not reachable here; see the module docs). The Modelica
/// Association's Reference FMUs implement the same masks in `src/fmi2Functions.c`
/// (`MASK_fmi2…`, github.com/modelica/Reference-FMUs).
pub(crate) const STANDARD: &str = "
fmi2SetDebugLogging            x x x x x x
fmi2FreeInstance               x x x x x x
fmi2SetupExperiment            x . . . . .
fmi2EnterInitializationMode    x . . . . .
fmi2ExitInitializationMode     . x . . . .
fmi2Terminate                  . . x x . .
fmi2Reset                      x x x x x x
fmi2GetReal                    . x x x x x
fmi2GetInteger                 . x x x x x
fmi2GetBoolean                 . x x x x x
fmi2GetString                  . x x x x x
fmi2SetReal                    x x x . . .
fmi2SetInteger                 x x x . . .
fmi2SetBoolean                 x x x . . .
fmi2SetString                  x x x . . .
fmi2GetFMUstate                x x x x x x
fmi2SetFMUstate                x x x x x x
fmi2FreeFMUstate               x x x x x x
fmi2SerializedFMUstateSize     x x x x x x
fmi2SerializeFMUstate          x x x x x x
fmi2DeSerializeFMUstate        x x x x x x
fmi2GetDirectionalDerivative   . x x x x x
fmi2SetRealInputDerivatives    x x x . . .
fmi2GetRealOutputDerivatives   . . x x x x
fmi2DoStep                     . . x . . .
fmi2CancelStep                 . . . . . .
fmi2GetStatus                  . . x x x .
fmi2GetRealStatus              . . x x x .
fmi2GetIntegerStatus           . . x x x .
fmi2GetBooleanStatus           . . x x x .
fmi2GetStringStatus            . . x x x .
";

/// The 34 functions of FMI 2.0 Co-Simulation: the 31 of the table and these three, which take
/// no instance (fmi2Instantiate only in the state "start/end", the other two in every state).
pub(crate) const INSTANCE_FREE: [&str; 3] =
    ["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate"];

pub(crate) fn standard_table() -> HashMap<&'static str, [bool; 6]> {
    let mut table = HashMap::new();
    for line in STANDARD.lines().filter(|l| !l.trim().is_empty()) {
        let mut cols = line.split_whitespace();
        let name = cols.next().unwrap();
        let marks: Vec<bool> = cols.map(|c| c == "x").collect();
        assert_eq!(marks.len(), 6, "{name}");
        assert!(
            table.insert(name, marks.try_into().unwrap()).is_none(),
            "{name} twice"
        );
    }
    assert_eq!(table.len() + INSTANCE_FREE.len(), 34);
    table
}

pub(crate) fn allowed(table: &HashMap<&str, [bool; 6]>, func: &str, phase: Phase) -> bool {
    let col = Phase::REACHABLE.iter().position(|p| *p == phase).unwrap();
    table[func][col]
}
