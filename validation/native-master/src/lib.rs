//! Native co-simulation master for the packed `MRDamper.fmu` and `SeatController.fmu`: the FMUs
//! through the `fmi` crate's importer (never the model crates), the 3-DOF plant and the seeded
//! ISO 8608 road of `seat_cab`, and the fmpy master's coupling (`validation/src/mrseat/cosim.py`):
//! Gauss–Seidel order, the seat accelerometer sampled with the force of the previous command, the
//! trapezoidal or zero-order force hold, the seeded sensor noise of `mrseat.sensors`, and the
//! columns of `columns.json`. Parameters are set by name with the type the modelDescription
//! declares; runs go in parallel (rayon). `mrseat.native` runs chunks of scenarios through the
//! binary (`--spec`), the tuner (`tune`) through the library.
//!
//! ```no_run
//! use std::{path::Path, sync::Arc};
//! use native_master::{Drive, ForceHold, Fmu, Master, PlantParams, RoadSource, Run};
//!
//! let damper = Fmu::load(Path::new("dist/MRDamper.fmu"))?;
//! let controller = Fmu::load(Path::new("dist/SeatController.fmu"))?;
//! let settings = vec![controller.assignment("strategy", "sh_add")?];
//! let master = Master::new(damper, Some(controller))?;
//! let road = Arc::new(RoadSource::generate(&seat_cab::RoadSpec {
//!     class: 4, speed: 1.0, seed: 0, duration: 30.0, rate: 1000.0, bump: None })?);
//! let run = Run { name: "road".into(), road, duration: 30.0, step: 1e-3,
//!                 force_hold: ForceHold::Trapezoid, plant: PlantParams::PAPER, damper: vec![],
//!                 drive: Drive::Controller(settings), noise: None };
//! println!("{}", master.simulate(&run)?.rows());
//! # Ok::<(), anyhow::Error>(())
//! ```

mod cosim;
mod enumerations;
mod fmu;
mod metrics;
mod noise;
pub mod progress;
mod road;
mod scenario;
pub mod spec;
mod table;
pub mod warnings;

pub use cosim::{Drive, ForceHold, Master, Run};
pub use fmu::{Assignment, Fmu, Kind, Value, Variable};
pub use metrics::{Metrics, metrics};
pub use noise::{NoiseSpec, SensorNoise};
pub use road::{RoadSource, Samples};
pub use scenario::Scenario;
pub use seat_cab::PlantParams;
pub use table::{Table, columns};
