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

fmi2_slave::export_fmi2!(MODELS);
