//! A zoned, time-dependent interpolated flow field: the flow stage's node values, interpolated
//! at tracer positions (paper section 2.1; `physics.md` section 3).
//!
//! The flow stage stores, per time step, nodes (interior face centres and boundary edge
//! centres) with seven values ([`COLUMNS`]: `u, v, du/dx, du/dy, dv/dx, dv/dy, mu`), grouped in
//! zones: a stator and, for the mixer, two rotor zones whose nodes are fixed in their rotor's
//! frame. Here:
//!
//! - a [`Zone`] is built once, in its own frame: its Shepard geometry ([`crate::shepard`]), its
//!   [`RigidMotion`] (`theta(t) = theta_0 + omega t` about a centre; `motion.rs` states how
//!   points, vectors and tensors turn), and its [`Region`] (which points it owns; `region.rs`);
//! - a [`ZonedField`] holds the zones and the two latest steps' values
//!   ([`ZonedField::push_step`], in place after the second), and is a [`VelocityField`]:
//!   the owning zone, the query turned into its frame, values and gradient interpolated there
//!   and turned back, linear in time between the two steps (`evaluate.rs`);
//! - [`FlowSample`] gives the stress `mu gdot` and the mixing index lambda (`kinematics.rs`).
//!
//! Each zone's interpolant sees only its own nodes, so a query near a sliding interface never
//! mixes nodes that move relative to each other (`physics.md` section 10).
//!
//! # Example
//!
//! ```
//! use track::field::{Disk, Everywhere, RigidMotion, VelocityField, Zone, ZonedField};
//! use track::shepard::ShepardParams;
//!
//! // A rotor disk of radius 0.5 turning at 2 rad/s inside a stator: solid-body rotation in the
//! // rotor, at rest outside (a made-up field, only to show the calls).
//! let grid = |r0: f64, r1: f64| -> Vec<[f64; 2]> {
//!     (0..40 * 40)
//!         .map(|i| [-1.0 + (i % 40) as f64 / 19.5, -1.0 + (i / 40) as f64 / 19.5])
//!         .filter(|p| (r0..r1).contains(&(p[0] * p[0] + p[1] * p[1]).sqrt()))
//!         .collect()
//! };
//! let (rotor_nodes, stator_nodes) = (grid(0.0, 0.6), grid(0.4, 2.0));
//! let omega = 2.0;
//! let rotor = Zone::new(
//!     rotor_nodes.clone(),
//!     ShepardParams::default(),
//!     RigidMotion::rotating([0.0, 0.0], 0.0, omega),
//!     Disk { centre: [0.0, 0.0], radius: 0.5 },
//! )?;
//! let stator = Zone::new(stator_nodes.clone(), ShepardParams::default(), RigidMotion::STATIONARY, Everywhere)?;
//! let motion = rotor.motion();
//! let mut field = ZonedField::new(vec![rotor, stator])?;
//! for (n, t) in [0.0, 0.1].into_iter().enumerate() {
//!     // Absolute components at the rotor nodes' absolute positions at time t.
//!     let rotor_values: Vec<f64> = rotor_nodes
//!         .iter()
//!         .map(|&xi| motion.to_absolute(xi, t))
//!         .flat_map(|p| [-omega * p[1], omega * p[0], 0.0, -omega, omega, 0.0, 1.0])
//!         .collect();
//!     // At rest, viscosity 1 (a viscosity must be > 0: it is interpolated in log form).
//!     let stator_values: Vec<f64> =
//!         stator_nodes.iter().flat_map(|_| [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).collect();
//!     field.push_step(t, &[rotor_values, stator_values])?;
//!     assert_eq!(field.times().len(), n + 1);
//! }
//! let s = field.sample([0.3, 0.0], 0.05)?;
//! assert!((s.velocity[1] - 0.6).abs() < 1e-12 && s.mixing_index() < 1e-12);
//! # Ok::<(), track::TrackError>(())
//! ```

mod evaluate;
mod kinematics;
mod motion;
mod push;
mod region;
mod sample;
mod zone;
mod zoned;

pub use kinematics::{mixing_index, rotation_norm_sq, shear_rate, strain_norm_sq};
pub use motion::{RigidMotion, Rotation};
pub use region::{Disk, Everywhere, Region};
pub use sample::{FlowSample, VelocityField, COLUMNS, VISCOSITY};
pub use zone::Zone;
pub use zoned::{GradientSource, ZonedField};

#[cfg(test)]
mod tests;
