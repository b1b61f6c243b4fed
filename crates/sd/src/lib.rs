//! Fractal agglomerates and Stokesian-dynamics DEM of their breakup in a linear flow.
//!
//! - [`analysis`]: the campaign's power-law fits, the Fr collapse and the fragment-size PDF.
//! - [`aggregate`]: tunable cluster-cluster aggregation (Thouy & Jullien 1994; Filippov 2000):
//!   agglomerates on the fractal law `N = k_f (Rg/a)^d_f`, one contact per collision.
//! - [`contact`]: interparticle forces: van der Waals with retardation, JKR contact with adhesion,
//!   sliding/rolling/twisting springs with plastic limits, the bond graph and its fragments.
//! - [`dem`]: the DEM time loop and the shear-ramp protocol of the paper ([`simulate_breakup`]):
//!   critical stress, fragments, restructuring.
//! - [`hydro`]: the hydrodynamics: two-sphere resistance functions, far-field FTS mobility,
//!   lubrication, the grand resistance matrix and the mobility problem
//!   ([`solve_mobility`], [`StokesianSystem`]).

pub mod aggregate;
pub mod analysis;
pub mod contact;
pub mod dem;
pub mod error;
pub mod hydro;

pub use dem::{
    rotate_to_orientation, simulate_breakup, BreakupResult, DemParams, DemProgress, HistoryRow,
    ShearRamp, Snapshot,
};
pub use error::SdError;
pub use hydro::{solve_mobility, HydroParams, MobilitySolution, Parallelism, StokesianSystem};
