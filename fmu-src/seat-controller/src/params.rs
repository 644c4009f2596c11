//! Controller parameters, the enumerated settings, the two presets, and validation.

use mr_damper::DamperParams;
use mr_damper::check::RangeError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::choice::{Choice, choice};

choice! {
    /// What the controller does; the codes are the FMU's `strategy` values (docs/equations.md: one
    /// FMU runs every row of the comparison).
    Strategy, "strategy" {
        /// 0 A.
        PassiveSoft = 0, "passive_soft", "Passive soft: 0 A";
        /// The constant current `i_passive`.
        PassiveConstant = 1, "passive_constant", "Passive: the constant current i_passive";
        /// `I_max` when `ż_s·ẋ > 0`, else 0 A.
        Skyhook = 2, "skyhook", "Skyhook on-off: I_max when dz_s/dt * dx/dt > 0, else 0 A";
        /// ADRC with the hybrid-trained ANFIS inverse.
        AdrcAnfis = 3, "adrc_anfis", "ADRC + ANFIS inverse (hybrid-trained)";
        /// ADRC with the CSA-trained ANFIS inverse.
        AdrcCsaAnfis = 4, "adrc_csa_anfis", "ADRC + CSA-ANFIS inverse";
        /// ADRC with the ICSA-trained ANFIS inverse (the paper's controller).
        AdrcIcsaAnfis = 5, "adrc_icsa_anfis", "ADRC + ICSA-ANFIS inverse (the paper's controller)";
        /// ADRC with the exact numerical inverse of the damper model.
        AdrcExact = 6, "adrc_exact", "ADRC + exact numerical inverse of the damper model";
        /// Acceleration-driven damper (Savaresi, Silani, Bittanti 2005).
        Add = 7, "add", "Acceleration-driven damper (ADD; Savaresi et al. 2005): I_max when d2z_s/dt2 * dx/dt > 0";
        /// Mixed skyhook–ADD (Savaresi & Spelta 2007).
        ShAdd = 8, "sh_add", "Mixed skyhook-ADD (Savaresi & Spelta 2007): skyhook below, ADD above the crossover sh_add_crossover";
        /// Clipped-optimal LQR on the estimated state (Dyke et al. 1996).
        LqrClipped = 9, "lqr_clipped", "Clipped-optimal LQR (Dyke et al. 1996) on the estimated seat-driver state";
    }
}

choice! {
    /// Where the parameters that are not set explicitly come from.
    Preset, "preset" {
        /// The paper's reading, kept so that its Table 4 stays reproducible.
        Paper = 0, "paper", "The paper's reading: r = 0, k_p = omega_c^2, k_d = 2 xi omega_c, the inverse asked for every demand";
        /// Found by measurement on the reference plant (`export tune`).
        Tuned = 1, "tuned", "Tuned by measurement on the reference plant (the default)";
    }
}

choice! {
    /// Which measurements the observation layer uses.
    Sensors, "sensors" {
        /// All five measurements, as given.
        Ideal = 0, "ideal", "All five measurements used as given";
        /// A seat accelerometer and a stroke sensor (optionally a cab accelerometer).
        Realistic = 1, "realistic", "Only seat_acceleration and stroke (and cab_acceleration with cab_accelerometer): the Kalman filters estimate velocities and position";
    }
}

choice! {
    /// The reference `r` of the PD law (Eq. 22).
    Reference, "reference" {
        /// `r = 0`: hold the absolute seat position (the paper).
        Zero = 0, "zero", "r = 0: hold the absolute seat position (the paper)";
        /// `r` = first-order low-pass of `z1`: regulate only the seat's fast motion.
        Washout = 1, "washout", "r = first-order low-pass of the seat displacement at washout_cutoff: regulate its fast part only";
    }
}

impl Strategy {
    /// Whether the current comes from an ANFIS inverse model (codes 3, 4, 5). The crate
    /// treats the three alike: which trained model is loaded is the caller's business.
    pub fn uses_anfis(self) -> bool {
        matches!(
            self,
            Strategy::AdrcAnfis | Strategy::AdrcCsaAnfis | Strategy::AdrcIcsaAnfis
        )
    }

    /// Whether the ADRC force demand drives the current (codes 3..=6).
    pub fn is_adrc(self) -> bool {
        self.uses_anfis() || self == Strategy::AdrcExact
    }
}

/// Noise model of the Kalman filter on the seat signals.
///
/// Measurements: seat displacement, velocity and acceleration with independent white noise
/// of variances `r_x`, `r_v`, `r_a`. Process: a constant-acceleration kinematic chain
/// driven by white jerk of intensity `q`. A variance of 0 declares that measurement exact:
/// the filter then passes it through unchanged (all three 0: no filtering at all). With
/// realistic sensors only `r_a` and `q` apply (see [`SensingParams`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct KalmanParams {
    /// Variance of the seat-displacement noise \[m²\], ≥ 0.
    pub r_x: f64,
    /// Variance of the seat-velocity noise [(m/s)²], ≥ 0.
    pub r_v: f64,
    /// Variance of the seat-acceleration noise [(m/s²)²], ≥ 0.
    pub r_a: f64,
    /// Intensity of the white jerk driving the kinematic model [m²/s⁵], > 0.
    pub q: f64,
}

impl Default for KalmanParams {
    /// Noise off (`r = 0`: measurements pass through) and `q = 100 m²/s⁵`: white jerk of
    /// ~45 m/s³ rms within ±10 Hz, the order of a seat on a class-D road.
    fn default() -> Self {
        Self {
            r_x: 0.0,
            r_v: 0.0,
            r_a: 0.0,
            q: 100.0,
        }
    }
}

/// The observation layer with realistic sensors (module `sensing`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensingParams {
    pub sensors: Sensors,
    /// A cab (floor) accelerometer is connected: `ẍ = z̈_s − z̈_c` is measured too.
    pub cab_accelerometer: bool,
    /// Cut-off of the high-pass that removes the accelerometers' bias [rad/s], > 0.
    pub accel_highpass: f64,
    /// Variance of the stroke-sensor noise \[m²\], > 0 with realistic sensors.
    pub r_stroke: f64,
    /// Jerk intensity of the stroke's kinematic model [m²/s⁵], > 0.
    pub q_stroke: f64,
    /// Variance of the zero pseudo-measurement of the seat displacement \[m²\], > 0: how far
    /// the estimate may drift from 0 (it bounds the integrated accelerometer).
    pub pseudo_r_x: f64,
    /// Variance of the zero pseudo-measurement of the seat velocity [(m/s)²], > 0.
    pub pseudo_r_v: f64,
}

impl Default for SensingParams {
    /// Ideal sensors; for the realistic mode a 0.3 rad/s bias high-pass, (20 µm)² stroke
    /// noise, the seat filter's jerk intensity for the stroke, and pseudo-measurements of
    /// (30 mm)² and (0.2 m/s)², about a class-D seat's rms motion.
    fn default() -> Self {
        Self {
            sensors: Sensors::Ideal,
            cab_accelerometer: false,
            accel_highpass: 0.3,
            r_stroke: 4e-10,
            q_stroke: 100.0,
            pseudo_r_x: 9e-4,
            pseudo_r_v: 4e-2,
        }
    }
}

/// The linearised seat–driver plant and the weights of the clipped-optimal LQR (module `lqr`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LqrParams {
    /// Driver mass `m_b` \[kg\] (Table 3).
    pub m_b: f64,
    /// Driver stiffness `k_b` \[N/m\].
    pub k_b: f64,
    /// Driver damping `c_b` [N s/m].
    pub c_b: f64,
    /// Seat suspension stiffness `k_s` \[N/m\].
    pub k_s: f64,
    /// Weight of the stroke `x²` against the driver acceleration² [1/s⁴], > 0 (it makes the
    /// seat-and-driver mode on `k_s` observable in the cost).
    pub q_stroke: f64,
    /// Weight of the force `F²` [1/kg²], > 0.
    pub r_force: f64,
}

impl Default for LqrParams {
    /// Table 3 and weights that keep the stroke within the damper's travel.
    fn default() -> Self {
        Self {
            m_b: 80.0,
            k_b: 102_000.0,
            c_b: 560.0,
            k_s: 13_160.0,
            q_stroke: 1e4,
            r_force: 1e-6,
        }
    }
}

/// Every parameter of [`crate::SeatController`] (SI units throughout).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    pub strategy: Strategy,
    /// Controller bandwidth `ω_c` [rad/s]: `k_p = ω_c²`, `k_d = 2ξω_c` unless set (Sect. 4.1).
    pub omega_c: f64,
    /// Observer bandwidth `ω_o` [rad/s]: `β = (3ω_o, 3ω_o², ω_o³)` (Eq. 25).
    pub omega_o: f64,
    /// Damping ratio `ξ` of the closed loop, Eq. (23) \[1\].
    pub xi: f64,
    /// PD gain `k_p` [1/s²] of Eq. (22); `None` = `ω_c²`.
    pub k_p: Option<f64>,
    /// PD gain `k_d` [1/s] of Eq. (22); `None` = `2ξω_c`.
    pub k_d: Option<f64>,
    /// Share of the estimated disturbance `z3` that the command cancels (Eq. 21: 1).
    pub disturbance_gain: f64,
    pub reference: Reference,
    /// Cut-off of the washout reference [rad/s], > 0.
    pub washout_cutoff: f64,
    /// A demand clipped at a bound commands that bound's current, the inverse is asked only
    /// strictly inside the feasible band and an ANFIS inverse only inside its training ranges.
    pub saturation_aware: bool,
    /// Nominal input gain `b_0` [1/kg] of `ÿ = f + b_0·u` with `u` the damper force;
    /// `None` = `−1/m_s` (Eqs. 17–18: the force acts as `−F` on the seat, docs/units-and-signs.md).
    pub b0: Option<f64>,
    /// Seat mass `m_s` \[kg\], the source of the default `b_0`.
    pub m_s: f64,
    /// Largest coil current \[A\]: commands are clamped to `[0, i_max]`, the on-off laws
    /// switch to it, and the limiter bounds and the exact inverse use the damper model with
    /// this range (it replaces `damper.i_max`).
    pub i_max: f64,
    /// Current of the passive constant-current strategy \[A\], in `[0, i_max]`.
    pub i_passive: f64,
    /// Crossover `α` of the mixed skyhook–ADD law [rad/s], > 0.
    pub sh_add_crossover: f64,
    pub lqr: LqrParams,
    pub sensing: SensingParams,
    pub kalman: KalmanParams,
    /// Exact inverse: stop when the current bracket is narrower than this \[A\], > 0.
    pub root_tol_current: f64,
    /// Exact inverse: stop when the force residual is at most this \[N\], ≥ 0.
    pub root_tol_force: f64,
    /// The damper model (Table 1 units, see `mr_damper`) behind the limiter bounds and the
    /// exact inverse. Its coil lag `tau` is not compensated: the inverse solves for the
    /// current the coefficients see.
    pub damper: DamperParams,
}

// The tuned preset's values, generated by build.rs from presets/tuned.json (`export tune`).
include!(concat!(env!("OUT_DIR"), "/tuned.rs"));

/// The tuned preset's value of the parameter `name` (FMU name), or `otherwise` when the tuned
/// preset keeps the paper's value; `const`, for static variable tables.
pub const fn tuned_or(name: &str, otherwise: f64) -> f64 {
    const fn same(a: &[u8], b: &[u8]) -> bool {
        if a.len() != b.len() {
            return false;
        }
        let mut i = 0;
        while i < a.len() {
            if a[i] != b[i] {
                return false;
            }
            i += 1;
        }
        true
    }
    let mut k = 0;
    while k < TUNED_VALUES.len() {
        if same(name.as_bytes(), TUNED_VALUES[k].0.as_bytes()) {
            return TUNED_VALUES[k].1;
        }
        k += 1;
    }
    otherwise
}

impl ControllerParams {
    /// The values of a preset for every parameter (`paper`: strategy 5, ICSA-ANFIS-ADRC).
    ///
    /// `Paper`: `ω_c = 50 rad/s`, `ω_o = 4ω_c`, `ξ = 1`, `k_p = ω_c²`, `k_d = 2ξω_c`, `r = 0`,
    /// full disturbance cancellation, the inverse asked for every demand, `b_0 = −1/m_s`,
    /// `m_s = 10 kg` (Table 3), `I_max = 3 A`, `i_passive = 1 A`, ideal noise-free sensors,
    /// root tolerances 1e-7 A / 1e-3 N, Table 1 damper. `Tuned`: the paper's values with those
    /// of `presets/tuned.json` (see its provenance) in place.
    pub fn preset(preset: Preset) -> Self {
        let paper = Self {
            strategy: Strategy::AdrcIcsaAnfis,
            omega_c: 50.0,
            omega_o: 200.0,
            xi: 1.0,
            k_p: None,
            k_d: None,
            disturbance_gain: 1.0,
            reference: Reference::Zero,
            washout_cutoff: 1.0,
            saturation_aware: false,
            b0: None,
            m_s: 10.0,
            i_max: 3.0,
            i_passive: 1.0,
            sh_add_crossover: 20.0,
            lqr: LqrParams::default(),
            sensing: SensingParams::default(),
            kalman: KalmanParams::default(),
            root_tol_current: 1e-7,
            root_tol_force: 1e-3,
            damper: DamperParams::PAPER,
        };
        match preset {
            Preset::Paper => paper,
            Preset::Tuned => tuned(paper),
        }
    }

    /// The nominal input gain in use: `b0`, or `−1/m_s` when it is `None`.
    pub fn b0(&self) -> f64 {
        self.b0.unwrap_or(-1.0 / self.m_s)
    }

    /// The PD gains `(k_p, k_d)` in use (Eq. 22).
    pub fn gains(&self) -> (f64, f64) {
        (
            self.k_p.unwrap_or(self.omega_c * self.omega_c),
            self.k_d.unwrap_or(2.0 * self.xi * self.omega_c),
        )
    }

    /// The damper model's parameters with the controller's current range.
    pub fn damper_params(&self) -> DamperParams {
        DamperParams {
            i_max: self.i_max,
            ..self.damper
        }
    }

    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<(), ParamError> {
        use Bound::{NonNegative, Positive};
        let (k_p, k_d) = self.gains();
        let s = &self.sensing;
        let l = &self.lqr;
        let checks = [
            ("omega_c", self.omega_c, Positive),
            ("omega_o", self.omega_o, Positive),
            ("xi", self.xi, Positive),
            ("k_p", k_p, NonNegative),
            ("k_d", k_d, NonNegative),
            ("disturbance_gain", self.disturbance_gain, NonNegative),
            ("washout_cutoff", self.washout_cutoff, Positive),
            ("m_s", self.m_s, Positive),
            ("i_max", self.i_max, Positive),
            ("i_passive", self.i_passive, NonNegative),
            ("sh_add_crossover", self.sh_add_crossover, Positive),
            ("lqr.m_b", l.m_b, Positive),
            ("lqr.k_b", l.k_b, Positive),
            ("lqr.c_b", l.c_b, NonNegative),
            ("lqr.k_s", l.k_s, NonNegative),
            ("lqr.q_stroke", l.q_stroke, Positive),
            ("lqr.r_force", l.r_force, Positive),
            ("sensing.accel_highpass", s.accel_highpass, Positive),
            ("sensing.r_stroke", s.r_stroke, NonNegative),
            ("sensing.q_stroke", s.q_stroke, Positive),
            ("sensing.pseudo_r_x", s.pseudo_r_x, Positive),
            ("sensing.pseudo_r_v", s.pseudo_r_v, Positive),
            ("kalman.r_x", self.kalman.r_x, NonNegative),
            ("kalman.r_v", self.kalman.r_v, NonNegative),
            ("kalman.r_a", self.kalman.r_a, NonNegative),
            ("kalman.q", self.kalman.q, Positive),
            ("root_tol_current", self.root_tol_current, Positive),
            ("root_tol_force", self.root_tol_force, NonNegative),
        ];
        for (field, value, bound) in checks {
            ParamError::finite(&[(field, value)])?;
            match bound {
                Positive => ParamError::require(value > 0.0, field, value, "> 0")?,
                NonNegative => ParamError::require(value >= 0.0, field, value, ">= 0")?,
            }
        }
        if let Some(b0) = self.b0 {
            ParamError::finite(&[("b0", b0)])?;
            ParamError::require(b0 != 0.0, "b0", b0, "!= 0 1/kg (nominally -1/m_s)")?;
        }
        ParamError::require(
            self.i_passive <= self.i_max,
            "i_passive",
            self.i_passive,
            "in [0, i_max]",
        )?;
        ParamError::require(
            s.sensors == Sensors::Ideal || s.r_stroke > 0.0,
            "sensing.r_stroke",
            s.r_stroke,
            "> 0 with realistic sensors (the stroke velocity is estimated from it)",
        )?;
        self.damper_params().validate().map_err(ParamError::Damper)
    }
}

/// The admissible range of a scalar parameter.
#[derive(Clone, Copy)]
enum Bound {
    Positive,
    NonNegative,
}

impl RangeError for ParamError {
    fn non_finite(field: &'static str, value: f64) -> Self {
        ParamError::NonFinite { field, value }
    }
    fn out_of_range(field: &'static str, value: f64, requirement: &'static str) -> Self {
        ParamError::OutOfRange {
            field,
            value,
            requirement,
        }
    }
}

/// Why a parameter set was refused; fields are named as in [`ControllerParams`] (nested
/// ones with their struct, e.g. `kalman.r_x`).
#[derive(Clone, Debug, PartialEq, Error)]
#[error("{}", self.message_for(self.field()))]
pub enum ParamError {
    /// An enumerated setting has an unknown code.
    Choice {
        field: &'static str,
        value: i32,
        allowed: String,
    },
    /// A field is NaN or infinite.
    NonFinite { field: &'static str, value: f64 },
    /// A field is outside its admissible range.
    OutOfRange {
        field: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// The damper model's parameters are invalid (fields of `damper`, with `i_max`).
    Damper(mr_damper::ParamError),
}

impl ParamError {
    /// The message with the offending field called `name` (e.g. the FMU variable it is).
    pub fn message_for(&self, name: &str) -> String {
        match self {
            ParamError::Choice { value, allowed, .. } => {
                format!("parameter {name} = {value} is not one of its values ({allowed})")
            }
            ParamError::NonFinite { value, .. } => {
                format!("parameter {name} = {value} is not finite")
            }
            ParamError::OutOfRange {
                value, requirement, ..
            } => format!("parameter {name} = {value} is out of range (must be {requirement})"),
            ParamError::Damper(e) => format!("damper model: {e}"),
        }
    }

    /// The field the error names (`damper` for the damper model's own).
    pub fn field(&self) -> &'static str {
        match self {
            ParamError::Choice { field, .. }
            | ParamError::NonFinite { field, .. }
            | ParamError::OutOfRange { field, .. } => field,
            ParamError::Damper(_) => "damper",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_preset_is_the_paper_and_valid() {
        let p = ControllerParams::preset(Preset::Paper);
        assert_eq!(p.validate(), Ok(()));
        assert_eq!(p.omega_o, 4.0 * p.omega_c);
        assert_eq!(p.b0(), -0.1);
        assert_eq!(p.gains(), (2500.0, 100.0));
        assert_eq!(p.strategy, Strategy::AdrcIcsaAnfis);
        assert_eq!((p.reference, p.saturation_aware), (Reference::Zero, false));
        assert_eq!(ControllerParams::preset(Preset::Tuned).validate(), Ok(()));
    }

    #[test]
    fn b0_follows_m_s_unless_set() {
        let p = ControllerParams {
            m_s: 12.5,
            ..ControllerParams::preset(Preset::Paper)
        };
        assert_eq!(p.b0(), -0.08);
        assert_eq!(
            ControllerParams {
                b0: Some(-0.2),
                ..p
            }
            .b0(),
            -0.2
        );
    }

    #[test]
    fn codes_round_trip_and_unknown_codes_list_the_values() {
        for (k, s) in Strategy::ALL.iter().enumerate() {
            assert_eq!(Strategy::from_code(k as i32), Ok(*s));
            assert_eq!(s.code(), k as i32);
        }
        let err = Strategy::from_code(10).unwrap_err();
        assert_eq!(err.field(), "strategy");
        assert!(err.to_string().contains("9 lqr_clipped"), "{err}");
        assert!(Preset::from_code(-1).is_err() && Sensors::from_code(2).is_err());
        let adrc: Vec<i32> = Strategy::ALL
            .iter()
            .filter(|s| s.is_adrc())
            .map(|s| s.code())
            .collect();
        assert_eq!(adrc, [3, 4, 5, 6]);
    }

    #[test]
    fn validation_names_the_field() {
        let d = ControllerParams::preset(Preset::Paper);
        let realistic = SensingParams {
            sensors: Sensors::Realistic,
            r_stroke: 0.0,
            ..d.sensing
        };
        let cases: Vec<(ControllerParams, &str)> = vec![
            (ControllerParams { omega_c: 0.0, ..d }, "omega_c"),
            (ControllerParams { omega_c: -1.0, ..d }, "omega_c"),
            (
                ControllerParams {
                    omega_o: f64::NAN,
                    ..d
                },
                "omega_o",
            ),
            (ControllerParams { xi: 0.0, ..d }, "xi"),
            (
                ControllerParams {
                    k_p: Some(-1.0),
                    ..d
                },
                "k_p",
            ),
            (
                ControllerParams {
                    k_d: Some(f64::INFINITY),
                    ..d
                },
                "k_d",
            ),
            (
                ControllerParams {
                    disturbance_gain: -0.5,
                    ..d
                },
                "disturbance_gain",
            ),
            (
                ControllerParams {
                    washout_cutoff: 0.0,
                    ..d
                },
                "washout_cutoff",
            ),
            (ControllerParams { m_s: 0.0, ..d }, "m_s"),
            (ControllerParams { b0: Some(0.0), ..d }, "b0"),
            (
                ControllerParams {
                    b0: Some(f64::NAN),
                    ..d
                },
                "b0",
            ),
            (ControllerParams { i_max: 0.0, ..d }, "i_max"),
            (
                ControllerParams {
                    i_passive: 3.5,
                    ..d
                },
                "i_passive",
            ),
            (
                ControllerParams {
                    sh_add_crossover: -2.0,
                    ..d
                },
                "sh_add_crossover",
            ),
            (
                ControllerParams {
                    lqr: LqrParams {
                        r_force: 0.0,
                        ..d.lqr
                    },
                    ..d
                },
                "lqr.r_force",
            ),
            (
                ControllerParams {
                    kalman: KalmanParams {
                        r_v: -1.0,
                        ..d.kalman
                    },
                    ..d
                },
                "kalman.r_v",
            ),
            (
                ControllerParams {
                    kalman: KalmanParams { q: 0.0, ..d.kalman },
                    ..d
                },
                "kalman.q",
            ),
            (
                ControllerParams {
                    sensing: realistic,
                    ..d
                },
                "sensing.r_stroke",
            ),
            (
                ControllerParams {
                    root_tol_current: 0.0,
                    ..d
                },
                "root_tol_current",
            ),
        ];
        for (p, field) in cases {
            assert_eq!(p.validate().map_err(|e| e.field()), Err(field));
        }
        let bad_damper = ControllerParams {
            damper: DamperParams {
                k0: 0.0,
                ..d.damper
            },
            ..d
        };
        assert!(
            bad_damper
                .validate()
                .unwrap_err()
                .to_string()
                .contains("k0")
        );
        // A flipped b0 is a legal experiment, and the controller's i_max replaces the damper's.
        assert_eq!(ControllerParams { b0: Some(0.1), ..d }.validate(), Ok(()));
        let narrow = ControllerParams { i_max: 2.0, ..d };
        assert_eq!(narrow.damper_params().i_max, 2.0);
    }
}
