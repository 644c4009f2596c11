//! The control strategies, one row each: code, item name, short label, family, the model file it
//! reads, its description and the law it builds. Everything else (the FMU's enumeration items, the
//! packed strategy catalogue the report reads, the documentation) is generated from this table.

use anfis::Anfis;

use crate::choice::Choice;
use crate::error::ControllerError;
use crate::law::Law;
use crate::laws;
use crate::params::ControllerParams;

/// What kind of law a strategy is (the report groups and colours rows by it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// A constant current.
    Passive,
    /// An on–off switch between 0 A and `I_max` on the estimated motion.
    OnOff,
    /// ADRC force command (Eqs. 20–22) through an inverse damper model.
    Adrc,
    /// A law that predicts with the 3-DOF plant model.
    ModelBased,
}

impl Family {
    pub const fn name(self) -> &'static str {
        match self {
            Family::Passive => "passive",
            Family::OnOff => "on_off",
            Family::Adrc => "adrc",
            Family::ModelBased => "model_based",
        }
    }
}

/// The law of a strategy, built from the parameters and, where the strategy reads one, its model.
pub(crate) type Build =
    fn(&ControllerParams, Option<Anfis>) -> Result<Box<dyn Law>, ControllerError>;

/// One strategy's facts.
#[derive(Clone, Copy)]
pub struct Facts {
    pub code: i32,
    pub name: &'static str,
    /// Short label for tables and legends.
    pub label: &'static str,
    pub family: Family,
    /// What the law does, in a sentence (the FMU's item description).
    pub description: &'static str,
    /// The ANFIS file in the FMU's `resources/` the law reads, for the given parameters.
    pub model_file: fn(&ControllerParams) -> Option<&'static str>,
    pub(crate) build: Build,
}

impl Facts {
    /// The file [`Facts::model_file`] names for each sensor configuration (in the order of
    /// [`crate::SENSOR_MODES`]), `p`'s other parameters kept.
    pub fn model_file_per_mode(&self, p: &ControllerParams) -> [Option<&'static str>; 3] {
        std::array::from_fn(|mode| {
            (self.model_file)(&ControllerParams {
                sensing: p.sensing.with_mode(mode),
                ..*p
            })
        })
    }
}

macro_rules! strategies {
    ($($(#[$doc:meta])* $variant:ident = $code:literal, $name:literal, $label:literal, $family:ident,
        $model:expr, $build:expr, $description:literal;)+) => {
        /// What the controller does; the codes are the FMU's `strategy` values.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        pub enum Strategy {
            $($(#[$doc])* $variant = $code,)+
        }

        /// Every strategy's facts, in code order.
        pub const STRATEGIES: &[Facts] = &[$(Facts {
            code: $code,
            name: $name,
            label: $label,
            family: Family::$family,
            description: $description,
            model_file: $model,
            build: $build,
        }),+];

        impl $crate::choice::Choice for Strategy {
            const SETTING: &'static str = "strategy";
            const ALL: &'static [Self] = &[$(Strategy::$variant),+];
            const ITEMS: &'static [$crate::choice::Item] = &[$($crate::choice::Item {
                code: $code,
                name: $name,
                label: $description,
            }),+];
            fn code(self) -> i32 {
                self as i32
            }
        }
    };
}

const fn none(_: &ControllerParams) -> Option<&'static str> {
    None
}

strategies! {
    /// 0 A.
    PassiveSoft = 0, "passive_soft", "Passive 0 A", Passive, none, laws::passive::build,
        "Passive soft: 0 A";
    /// The constant current `i_passive`.
    PassiveConstant = 1, "passive_constant", "Passive", Passive, none, laws::passive::build,
        "Passive: the constant current i_passive";
    /// `I_max` when `ż_s·ẋ > 0`, else 0 A.
    Skyhook = 2, "skyhook", "Skyhook", OnOff, none, laws::on_off::build,
        "Skyhook on-off: I_max when dz_s/dt * dx/dt > 0, else 0 A";
    /// ADRC with the hybrid-trained ANFIS inverse.
    AdrcAnfis = 3, "adrc_anfis", "ANFIS-ADRC", Adrc, |_| Some("anfis.json"), laws::adrc::build,
        "ADRC + ANFIS inverse (hybrid-trained)";
    /// ADRC with the CSA-trained ANFIS inverse.
    AdrcCsaAnfis = 4, "adrc_csa_anfis", "CSA-ANFIS-ADRC", Adrc, |_| Some("csa_anfis.json"),
        laws::adrc::build, "ADRC + CSA-ANFIS inverse";
    /// ADRC with the ICSA-trained ANFIS inverse (the paper's controller).
    AdrcIcsaAnfis = 5, "adrc_icsa_anfis", "ICSA-ANFIS-ADRC", Adrc, |_| Some("icsa_anfis.json"),
        laws::adrc::build, "ADRC + ICSA-ANFIS inverse (the paper's controller)";
    /// ADRC with the exact numerical inverse of the damper model.
    AdrcExact = 6, "adrc_exact", "Exact-inverse ADRC", Adrc, none, laws::adrc::build,
        "ADRC + exact numerical inverse of the damper model";
    /// Acceleration-driven damper (Savaresi, Silani, Bittanti 2005).
    Add = 7, "add", "ADD", OnOff, none, laws::on_off::build,
        "Acceleration-driven damper (ADD; Savaresi et al. 2005): I_max when d2z_s/dt2 * dx/dt > 0";
    /// Mixed skyhook–ADD (Savaresi & Spelta 2007).
    ShAdd = 8, "sh_add", "SH-ADD", OnOff, none, laws::on_off::build,
        "Mixed skyhook-ADD (Savaresi & Spelta 2007): skyhook below, ADD above the crossover sh_add_crossover";
    /// Clipped-optimal LQR on the estimated state (Dyke et al. 1996).
    LqrClipped = 9, "lqr_clipped", "Clipped LQR", ModelBased, none, laws::lqr::build,
        "Clipped-optimal LQR (Dyke et al. 1996) on the estimated seat-driver state";
    /// Model predictive control of the damper force on the 3-DOF plant.
    Mpc = 10, "mpc", "MPC", ModelBased, laws::mpc::model_file, laws::mpc::build,
        "Model predictive control of the damper force on the 3-DOF plant (Kalman-estimated state, road velocity predicted zero, the damper's force band as constraint), through the inverse of mpc_inverse";
    /// The MPC made explicit: an ANFIS policy of the estimated plant state.
    MpcAnfis = 11, "mpc_anfis", "MPC-ANFIS", ModelBased, laws::mpc::explicit::model_file,
        laws::mpc::explicit::build,
        "Explicit MPC: an ANFIS policy (mpc_anfis_<sensors>.json, one per sensor configuration) of the Kalman-estimated plant state, trained on the MPC's decisions at the states it visits (DAgger), giving the force's place in the damper's band, through the exact inverse";
}

impl Strategy {
    /// The strategy with item name `name` (`const`, for the defaults).
    pub const fn by_name(name: &str) -> Option<Strategy> {
        let (all, items) = (<Strategy as Choice>::ALL, <Strategy as Choice>::ITEMS);
        let mut k = 0;
        while k < items.len() {
            if crate::params::same(items[k].name.as_bytes(), name.as_bytes()) {
                return Some(all[k]);
            }
            k += 1;
        }
        None
    }

    /// This strategy's row of [`STRATEGIES`].
    pub fn facts(self) -> &'static Facts {
        let code = self as i32;
        STRATEGIES
            .iter()
            .find(|f| f.code == code)
            .expect("every variant has its row")
    }

    /// Whether the current comes from an ANFIS inverse model of `resources/` (its model file).
    pub fn uses_anfis(self) -> bool {
        self.facts().family == Family::Adrc && self != Strategy::AdrcExact
    }

    /// The inputs of the ANFIS model the strategy reads: an inverse's 4, `mpc_anfis`'s policy's 6.
    pub fn model_inputs(self) -> usize {
        if self == Strategy::MpcAnfis {
            crate::POLICY_INPUTS
        } else {
            crate::INVERSE_INPUTS
        }
    }

    /// Whether the ADRC force demand drives the current.
    pub fn is_adrc(self) -> bool {
        self.facts().family == Family::Adrc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_in_code_order_with_unique_names_and_labels() {
        for (k, f) in STRATEGIES.iter().enumerate() {
            assert_eq!(f.code, k as i32);
            assert_eq!(Strategy::ALL[k].facts().name, f.name);
            for g in &STRATEGIES[..k] {
                assert!(
                    g.name != f.name && g.label != f.label,
                    "{} / {}",
                    g.name,
                    f.name
                );
            }
        }
    }
}
