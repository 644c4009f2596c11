//! `MRDamper`: the variable table of the damper FMU and its adapter onto the `mr-damper` model.

use mr_damper::{DamperParams, DamperState, InputMode, MrDamper, ParamError, SolverSettings};
use serde::{Deserialize, Serialize};

use fmi2_slave::{
    ConfigError, DefaultExperiment, Experiment, InstanceContext, Log, Model, ModelError, ModelInfo,
    Outcome, Unit, Values, Var,
};

const P: DamperParams = DamperParams::PAPER;
const S: SolverSettings = SolverSettings {
    rtol: 1e-6,
    atol: 1e-6,
    max_substeps: 50_000,
    input_mode: InputMode::Extrapolate,
};
const INPUTS: &[&str] = &["stroke", "stroke_velocity", "current"];

use fmi2_slave::table::fixed_real as coefficient;

fmi2_slave::variable_table! {
    /// The damper's variables: value references and typed accessors.
    mod vr, static VARIABLES;
    STROKE: f64 = real("stroke")
        .describe("Damper stroke x = z_s - z_c (seat above cab, positive in extension)")
        .input()
        .unit("m")
        .start_real(0.0)
        .nominal(0.02),
    STROKE_VELOCITY: f64 = real("stroke_velocity")
        .describe("Stroke velocity v = dx/dt; must be the derivative of stroke")
        .input()
        .unit("m/s")
        .start_real(0.0)
        .nominal(0.2),
    CURRENT: f64 = real("current")
        .describe("Commanded coil current; held over the step, clamped to [0, I_max]")
        .input()
        .unit("A")
        .start_real(0.0)
        .min_real(0.0),
    FORCE: f64 = real("force")
        .describe("Damper force F of Eq. 4; acts -F on the seat and +F on the cab (resists extension)")
        .output(INPUTS)
        .unit("N")
        .nominal(100.0),
    CURRENT_EFFECTIVE: f64 = real("current_effective")
        .describe("Current acting on the fluid: the clamped command, through the coil lag when tau > 0")
        .output(&["current"])
        .unit("A"),
    I_MAX: f64 = real("I_max")
        .describe("Largest coil current; commands above it are clamped (with Table 1, alpha(I) < 0 above about 3.06 A, so a larger I_max is refused)")
        .tunable_parameter()
        .unit("A")
        .start_real(P.i_max)
        .min_real(1e-6),
    TAU: f64 = real("tau")
        .describe("Time constant of the first-order coil/field lag (0 = none, as in the paper)")
        .tunable_parameter()
        .unit("s")
        .start_real(P.tau)
        .min_real(0.0),
    C0_A2: f64 = coefficient("c0_a2", "c0(I) = c0_a2 I^2 + c0_a1 I + c0_a0 (Table 1): coefficient of I^2 [N.s/mm per A^2]", "N.s/mm", P.c0.a2),
    C0_A1: f64 = coefficient("c0_a1", "c0(I): coefficient of I [N.s/mm per A]", "N.s/mm", P.c0.a1),
    C0_A0: f64 = coefficient("c0_a0", "c0(I): constant term", "N.s/mm", P.c0.a0),
    C1_A2: f64 = coefficient("c1_a2", "c1(I) = c1_a2 I^2 + c1_a1 I + c1_a0 (Table 1): coefficient of I^2 [N.s/mm per A^2]", "N.s/mm", P.c1.a2),
    C1_A1: f64 = coefficient("c1_a1", "c1(I): coefficient of I [N.s/mm per A]", "N.s/mm", P.c1.a1),
    C1_A0: f64 = coefficient("c1_a0", "c1(I): constant term", "N.s/mm", P.c1.a0),
    ALPHA_A2: f64 = coefficient("alpha_a2", "alpha(I) = alpha_a2 I^2 + alpha_a1 I + alpha_a0 (Table 1): coefficient of I^2 [N/mm per A^2]", "N/mm", P.alpha.a2),
    ALPHA_A1: f64 = coefficient("alpha_a1", "alpha(I): coefficient of I [N/mm per A]", "N/mm", P.alpha.a1),
    ALPHA_A0: f64 = coefficient("alpha_a0", "alpha(I): constant term", "N/mm", P.alpha.a0),
    BETA: f64 = coefficient("beta", "Bouc-Wen beta (Table 1; with n = 1 in 1/mm)", "1/mm", P.beta),
    GAMMA: f64 = coefficient("gamma", "Bouc-Wen gamma (Table 1; with n = 1 in 1/mm)", "1/mm", P.gamma),
    A: f64 = real("A")
        .describe("Bouc-Wen A (Table 1), dimensionless")
        .fixed_parameter()
        .start_real(P.a),
    N: f64 = real("n")
        .describe("Bouc-Wen exponent n (Table 1), >= 1")
        .fixed_parameter()
        .start_real(P.n)
        .min_real(1.0),
    K0: f64 = coefficient("k0", "Stiffness k0 in parallel with the Bouc-Wen element (Table 1)", "N/mm", P.k0),
    K1: f64 = coefficient("k1", "Accumulator stiffness k1 (Table 1)", "N/mm", P.k1),
    X0: f64 = coefficient("x0", "Offset x0 of the accumulator spring (Table 1)", "mm", P.x0),
    RTOL: f64 = real("rtol")
        .describe("Relative tolerance of the error-controlled Dormand-Prince 5(4) integration of y and z")
        .fixed_parameter()
        .start_real(S.rtol)
        .min_real(1e-14)
        .max_real(1.0),
    ATOL: f64 = coefficient("atol", "Absolute tolerance of the integration of y and z", "mm", S.atol),
    EXTRAPOLATE: bool = boolean("extrapolate_inputs")
        .describe("Continue stroke and velocity over a step with the acceleration estimated from the previous sample (second order); false: velocity held")
        .fixed_parameter()
        .start_boolean(true),
}

static UNITS: [Unit; 9] = [
    Unit::si("m", 0, 1, 0, 0),
    Unit::si("m/s", 0, 1, -1, 0),
    Unit::si("A", 0, 0, 0, 1),
    Unit::si("N", 1, 1, -2, 0),
    Unit::si("s", 0, 0, 1, 0),
    Unit::si("N.s/mm", 1, 0, -1, 0).scaled(1000.0),
    Unit::si("N/mm", 1, 0, -2, 0).scaled(1000.0),
    Unit::si("1/mm", 0, -1, 0, 0).scaled(1000.0),
    Unit::si("mm", 0, 1, 0, 0).scaled(0.001),
];

static INFO: ModelInfo = ModelInfo {
    identifier: "MRDamper",
    description: "Magnetorheological seat damper: improved (Spencer-type) Bouc-Wen model, Eq. 4 / Table 1 of Yang et al.",
    version: "1.0.0",
    variables: &VARIABLES,
    units: &UNITS,
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 2.0,
        step_size: 0.001,
        tolerance: None,
    },
    documentation_html: include_str!("damper_doc.html"),
    resources: &[],
};

/// `mr-damper`'s field names and the FMU variables they are.
const FIELD_NAMES: [(&str, &str); 20] = [
    ("c0.a2", "c0_a2"),
    ("c0.a1", "c0_a1"),
    ("c0.a0", "c0_a0"),
    ("c1.a2", "c1_a2"),
    ("c1.a1", "c1_a1"),
    ("c1.a0", "c1_a0"),
    ("alpha.a2", "alpha_a2"),
    ("alpha.a1", "alpha_a1"),
    ("alpha.a0", "alpha_a0"),
    ("beta", "beta"),
    ("gamma", "gamma"),
    ("a", "A"),
    ("n", "n"),
    ("k0", "k0"),
    ("k1", "k1"),
    ("x0", "x0"),
    ("i_max", "I_max"),
    ("tau", "tau"),
    ("rtol", "rtol"),
    ("atol", "atol"),
];

/// A refused damper parameter as an error naming the FMU variables.
fn config_error(e: &ParamError) -> ConfigError {
    let field_error = |field: &str, message: String| match FIELD_NAMES.iter().find(|f| f.0 == field)
    {
        Some(&(_, variable)) => ConfigError::variable(variable, message),
        None => ConfigError::general(format!("{e} (a setting this FMU does not expose)")),
    };
    match *e {
        ParamError::NonFinite { field, value } => {
            field_error(field, format!("{value} is not finite"))
        }
        ParamError::OutOfRange {
            field,
            value,
            requirement,
        } => field_error(
            field,
            format!("{value} is out of range (must be {requirement})"),
        ),
        ParamError::NegativeCoefficient {
            coefficient: c,
            current,
            value,
        } => ConfigError::general(format!(
            "{c}(I) = {c}_a2 I^2 + {c}_a1 I + {c}_a0 is {value} < 0 at I = {current} A (must be >= 0 on [0, I_max])"
        )),
        ParamError::NoDamping { current, value } => ConfigError::general(format!(
            "c0(I) + c1(I) (c0_a2, c0_a1, c0_a0, c1_a2, c1_a1, c1_a0) is {value} N.s/mm <= 0 at I = {current} A (must be > 0 on [0, I_max])"
        )),
        ParamError::UnboundedHysteresis { .. } => ConfigError::general(e.to_string()),
    }
}

fn params(v: &Values) -> DamperParams {
    let q = |a2: Var<f64>, a1: Var<f64>, a0: Var<f64>| {
        mr_damper::Quadratic::new(a2.get(v), a1.get(v), a0.get(v))
    };
    DamperParams {
        c0: q(vr::C0_A2, vr::C0_A1, vr::C0_A0),
        c1: q(vr::C1_A2, vr::C1_A1, vr::C1_A0),
        alpha: q(vr::ALPHA_A2, vr::ALPHA_A1, vr::ALPHA_A0),
        beta: vr::BETA.get(v),
        gamma: vr::GAMMA.get(v),
        a: vr::A.get(v),
        n: vr::N.get(v),
        k0: vr::K0.get(v),
        k1: vr::K1.get(v),
        x0: vr::X0.get(v),
        i_max: vr::I_MAX.get(v),
        tau: vr::TAU.get(v),
    }
}

fn settings(v: &Values) -> SolverSettings {
    SolverSettings {
        rtol: vr::RTOL.get(v),
        atol: vr::ATOL.get(v),
        input_mode: if vr::EXTRAPOLATE.get(v) {
            InputMode::Extrapolate
        } else {
            InputMode::Hold
        },
        ..S
    }
}

pub struct DamperFmu {
    damper: MrDamper,
    /// The last command was above I_max (log once per burst).
    clamping: bool,
}

#[derive(Clone, Serialize, Deserialize)]
pub struct DamperFmuState {
    params: DamperParams,
    settings: SolverSettings,
    state: DamperState,
}

impl DamperFmu {
    fn inputs(v: &Values) -> (f64, f64, f64) {
        (
            vr::STROKE.get(v),
            vr::STROKE_VELOCITY.get(v),
            vr::CURRENT.get(v),
        )
    }

    fn write_outputs(&self, v: &mut Values, x: f64, xv: f64, i: f64) {
        vr::FORCE.set(v, self.damper.force(x, xv, i));
        vr::CURRENT_EFFECTIVE.set(v, self.damper.effective_current(i));
    }
}

impl Model for DamperFmu {
    type State = DamperFmuState;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_: &InstanceContext, values: &Values) -> Result<Self, ConfigError> {
        let damper =
            MrDamper::new(params(values), settings(values)).map_err(|e| config_error(&e))?;
        Ok(DamperFmu {
            damper,
            clamping: false,
        })
    }

    fn initialize(
        &mut self,
        v: &mut Values,
        _: &Experiment,
        _: &mut dyn Log,
    ) -> Result<(), ConfigError> {
        let mut damper = MrDamper::new(params(v), settings(v)).map_err(|e| config_error(&e))?;
        let (x, _, i) = Self::inputs(v);
        damper.initialize(x, i);
        self.damper = damper;
        Ok(())
    }

    fn parameters_changed(&mut self, v: &Values) -> Result<(), ConfigError> {
        self.damper
            .set_params(params(v))
            .map_err(|e| config_error(&e))
    }

    fn compute_outputs(&mut self, v: &mut Values, _: &mut dyn Log) -> Result<Outcome, ModelError> {
        let (x, xv, i) = Self::inputs(v);
        self.write_outputs(v, x, xv, i);
        Ok(Outcome::Ok)
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<Outcome, ModelError> {
        let (x, xv, i) = Self::inputs(v);
        let above = i > self.damper.params().i_max;
        if above && !self.clamping {
            log.event(&format!(
                "current {i} A above I_max = {} A: clamped (logged once until it is back in range)",
                self.damper.params().i_max
            ));
        }
        self.clamping = above;
        let (x_end, v_end) = self.damper.extrapolated_inputs(x, xv, h);
        self.damper
            .step(x, xv, i, h)
            .map_err(|e| ModelError::Discard(e.to_string()))?;
        // Outputs at t + h: the inputs as continued over the step, until the master sets new ones.
        self.write_outputs(v, x_end, v_end, i);
        Ok(Outcome::Ok)
    }

    fn state(&self) -> DamperFmuState {
        DamperFmuState {
            params: *self.damper.params(),
            settings: *self.damper.settings(),
            state: self.damper.state().clone(),
        }
    }

    fn set_state(&mut self, s: DamperFmuState, _: &Values) -> Result<(), ConfigError> {
        let mut damper = MrDamper::new(s.params, s.settings).map_err(|e| config_error(&e))?;
        damper
            .restore(s.state)
            .map_err(|e| ConfigError::general(e.to_string()))?;
        self.damper = damper;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_slave::{BaseType, Causality};

    fn refusal(name: &str, value: f64) -> Option<ConfigError> {
        let mut v = Values::start(&INFO);
        let var = INFO.find(name).unwrap();
        v.real[var.vr as usize] = value; // bypassing the runtime's checks
        let ctx = InstanceContext {
            instance_name: "test".into(),
            resource_dir: None,
        };
        DamperFmu::instantiate(&ctx, &v).err()
    }

    /// Every Real parameter: a non-finite value is refused naming that FMU variable, and so is a
    /// far negative one (x0, an offset, takes any value).
    #[test]
    fn every_parameter_error_names_the_fmu_variable() {
        let params = INFO
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.base_type() == BaseType::Real);
        for var in params {
            let e = refusal(var.name, f64::NAN).expect("NaN refused");
            assert_eq!(e.variable_name(), Some(var.name), "{e}");
            match refusal(var.name, -1e6) {
                Some(e) => assert!(e.to_string().contains(var.name), "{}: {e}", var.name),
                None => assert_eq!(var.name, "x0"),
            }
        }
        assert_eq!(
            refusal("I_max", -1.0).unwrap().to_string(),
            "'I_max': -1 is out of range (must be > 0 A)"
        );
    }
}
