//! Cell-centred, collocated finite volumes for the inertia-free flow of a power-law fluid.
//!
//! - [`params`]: the fluid (`mu = k gdot^(n-1)`, bounded) and iteration settings.
//! - [`links`]: the discrete connectivity of a posed mesh (faces and interface segments alike).
//! - [`gradient`]: least-squares cell gradients.
//! - [`pattern`], [`assemble`], [`linear`]: the coupled velocity-pressure matrix, its assembly
//!   (Rhie-Chow-type stabilisation, deferred non-orthogonal and skewness corrections) and its
//!   sparse LU with reused symbolic analysis.
//! - [`anderson`], [`stokes`]: the Picard iteration on the viscosity, Anderson-accelerated.
//! - [`solution`]: per-cell fields, derived quantities and the tracking nodes.
//! - [`quasi_steady`]: one steady Stokes solve per rotor position.
//! - [`transient`]: time marching on the sliding mesh (BDF2), inertia kept.
//! - [`window`]: one matrix pattern (and symbolic analysis) for a window of rotor angles.
//! - [`mirror`]: the mixer's quarter-turn mirror and reversed point-reflection symmetries, as
//!   warm starts.

pub mod anderson;
pub mod assemble;
pub mod gradient;
pub mod linear;
pub mod links;
pub mod mirror;
pub mod params;
pub mod pattern;
pub mod projection;
pub mod quasi_steady;
pub mod solution;
pub mod stokes;
pub mod supernodal;
pub mod supernodal_factor;
pub mod transient;
pub(crate) mod vector_state;
pub mod window;

pub use assemble::State;
pub use mirror::{QuarterTurnMirror, ReversedReflection};
pub use params::{Factorisation, FlowParams};
pub use quasi_steady::QuasiSteadySolver;
pub use solution::{NodeLocation, Solution, TrackingNodes};
pub use stokes::SolveInfo;
pub use transient::TransientSolver;

#[cfg(test)]
mod tests;
