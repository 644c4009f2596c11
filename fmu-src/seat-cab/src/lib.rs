//! The driver–seat–cab plant of the paper (Eq. 1, Table 3): driver body `z_b`, seat `z_s` and cab
//! floor `z_c` on the road (base) `z_0`, the MR damper force between seat and cab as an input.
//! [`Plant`] advances it exactly over a communication step for a held force and a road linear over
//! the step; [`Road`] is a seeded ISO 8608 road (the harmonic synthesis of `validation/src/mrseat/roads.py`,
//! same numbers for the same seed).

mod expm;
mod fft;
mod params;
mod pcg64;
mod plant;
mod road;

pub use expm::Expm;
pub use params::{ParamError, PlantParams};
pub use pcg64::Pcg64;
pub use plant::{Plant, PlantState, continuous_matrices};
pub use road::{Bump, Road, RoadError, RoadSpec, psd_level};
