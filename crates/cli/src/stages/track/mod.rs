//! The tracking stage: tracers advected through the mixer's flow, either from a stored flow
//! file or beside the flow solver, into per-tracer position, stress and mixing-index histories.
//!
//! - [`MixerDomain`] (`domain.rs`): the mixer's fluid region at the rotor angles of time t,
//!   built from the flow stage's geometry for the tracers' put-back.

mod domain;

pub use domain::{MixerDomain, ROTOR_WINDOW};
