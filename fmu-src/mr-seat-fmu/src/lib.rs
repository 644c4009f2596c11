//! The one cdylib behind every FMU of mr-seat-fmu. Each model is an adapter from a plain model crate
//! onto the `fmi2-slave` runtime; `fmi2Instantiate` picks it by the GUID of its modelDescription.xml.

mod controller_doc;
pub mod controller_fmu;
pub mod damper_fmu;
pub mod seatcab_fmu;

use fmi2_slave::{ModelEntry, entry};

/// Every model this binary serves.
pub static MODELS: [ModelEntry; 3] = [
    entry::<damper_fmu::DamperFmu>(),
    entry::<controller_fmu::ControllerFmu>(),
    entry::<seatcab_fmu::SeatCabFmu>(),
];

/// Files a model's `resources/` holds that the packer generates from the code (beside the trained
/// models `ModelInfo::resources` names): `(file name, contents)`.
pub fn generated_resources(identifier: &str) -> Vec<(&'static str, Vec<u8>)> {
    match identifier {
        "SeatController" => vec![(
            controller_fmu::STRATEGY_CATALOGUE,
            controller_fmu::strategy_catalogue().into_bytes(),
        )],
        _ => Vec::new(),
    }
}

fmi2_slave::export_fmi2!(MODELS);
