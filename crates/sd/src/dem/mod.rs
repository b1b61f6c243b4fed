//! Stokesian-dynamics DEM of agglomerate breakup under a shear ramp (paper section 2.2 and 3.2;
//! physics.md section 5).
//!
//! [`simulate_breakup`] takes an agglomerate (sphere centres in units of `a`, e.g. from
//! [`crate::aggregate::generate`], turned with [`rotate_to_orientation`]), the model
//! ([`DemParams`]) and the protocol ([`ShearRamp`]), and returns the critical stress, the
//! fragment sizes after the first breakup and at equilibrium, the history of `Rg/a` and of the
//! mean coordination number, and snapshots ([`BreakupResult`]).
//!
//! # The model
//!
//! Inertia-free force and torque balance on every sphere (paper eq. 4): the hydrodynamic force
//! and torque balance the interparticle ones, so the velocities follow from the mobility
//! problem of Stokesian dynamics (FTS, [`crate::hydro`]) with the interparticle loads as the
//! external forces and torques and the imposed linear flow of the ramp:
//!
//! - bonded pairs (in contact): JKR normal force with adhesion, sliding, rolling and twisting
//!   springs with their plastic limits ([`crate::contact::Bond`]);
//! - unbonded pairs with a surface gap under the cutoff: van der Waals attraction with
//!   retardation ([`crate::contact::VanDerWaals`]).
//!
//! # Time integration (explicit Euler)
//!
//! One step from `t_n` to `t_n + dt`, positions `x_n`, springs `xi_n`, loads `F_n`, `T_n`
//! (computed at `x_n`):
//!
//! 1. the grand resistance matrix at `x_n`: every [`DemParams::far_field_refresh`] steps
//!    recomputed whole (far field, lubrication) and its `6N x 6N` block factorised; in between
//!    the far field of the last refresh turned with the agglomerate's best-fit rotation, the
//!    lubrication rebuilt exactly, and the system solved by conjugate gradients preconditioned
//!    with the last factorisation, to [`DemParams::solve_tolerance`]
//!    ([`crate::hydro::GrandResistance::follow`]; the agglomerate turns by a strain of about
//!    `gdot dt` per step and deforms far less, so the far field drifts slowly; its error is
//!    measured by a test against a refresh every step);
//! 2. velocities `U_n`, `Omega_n` from the mobility problem with `F_n`, `T_n` and the gradient
//!    at `t_n`;
//! 3. `x_{n+1} = x_n + U_n dt`;
//! 4. every bond: pull-off check at `x_{n+1}` (a pair separated past the JKR pull-off overlap
//!    breaks), springs carried to the new line of centres and advanced with `U_n`, `Omega_n`
//!    (`xi_{n+1} = xi_n + rate_n dt`, truncated at the maximum elongation), loads at
//!    `x_{n+1}` ([`crate::contact::update`]);
//! 5. new bonds for unbonded pairs that touch at `x_{n+1}`; van der Waals for the other pairs
//!    within the cutoff;
//! 6. fragments (connected components of the bond graph) and the ramp's bookkeeping.
//!
//! The run starts with bonds between the input spheres that touch (gap at most
//! [`DemParams::initial_contact_gap`]), springs unloaded. The generator's contacts sit at zero
//! gap, where the JKR force is adhesive (`-(8/9) F_c`): the contacts first settle into their
//! equilibrium overlap `delta_0`, a transient of a few hundred steps at low stress.
//!
//! Stability: near contact the relative normal motion is resisted by lubrication
//! (`~ 6 pi mu a (a/4h)` at the floor gap `h = l_0`), so the stiffest mode relaxes on
//! `zeta/k_n ~ 1.4e-6 s * (mu / Pa s)`: explicit Euler at `dt = 1e-5 s` is stable for
//! `mu` above about 4 Pa s with the default contact model, and resolves it with `mu = 1e3`.
//!
//! # Units
//!
//! Positions are kept in units of `a` and the hydrodynamics is solved in units of `a` and
//! `mu` (forces over `mu a^2 / s`, torques over `mu a^3 / s`), where the matrices are of order
//! one (physics.md section 10); time is in seconds. The contact laws are evaluated in SI at
//! `a x` (they are pairwise and well scaled on their own: forces of order `F_c ~ 1e-8 N`).
//!
//! # Restructuring
//!
//! When a spring reaches its maximum elongation it stops extending: the contact slides, rolls
//! or twists irreversibly (a plastic slip, counted in [`BreakupResult::plastic_slips`]). The
//! agglomerate then compacts: spheres that come into contact form new bonds
//! ([`BreakupResult::restructuring_events`]), the coordination number rises above the
//! isostatic 2 and `Rg/a` falls, as in the paper's Fig. 7.
//!
//! # The protocol and the stable-distribution criterion
//!
//! See [`ShearRamp`]: the stress rises linearly; the first breakup is the first step at whose
//! end the bond graph has more than one connected component and keeps more than one for the
//! next [`ShearRamp::confirm_steps`] steps (near the pull-off a bond can break and van der Waals
//! pull the piece back into contact a few steps later: such a healed split is not a breakup);
//! `sigma_cr` is the stress of that step. The stress is then held. The fragment distribution is stable, and the run ends,
//! when the sorted list of fragment sizes has not changed for
//! [`ShearRamp::hold_steps_stable`] consecutive steps (a fragment that splits again, or two
//! that re-aggregate, restart the count).

mod neighbours;
mod orientation;
mod params;
mod result;
mod simulate;
mod state;
#[cfg(test)]
mod tests;

pub use orientation::rotate_to_orientation;
pub use params::{DemParams, ShearRamp, SIMPLE_SHEAR, TRACE_TOLERANCE};
pub use result::{BreakupResult, DemProgress, HistoryRow, Phase, Snapshot};

use crate::error::SdError;
use std::ops::ControlFlow;

/// Runs one shear ramp on the agglomerate `positions_in_a` (sphere centres in units of the
/// radius `params.contact.radius`) and returns its breakup ([`BreakupResult`]); see the
/// [module documentation](self) for the model and the protocol.
///
/// The observer is called every [`ShearRamp::record_every`] steps with the progress; returning
/// [`ControlFlow::Break`] stops the run, which then returns what it has with
/// `stopped_early = true`.
///
/// Errors: bad parameters (the field and its range), fewer than two spheres, non-finite
/// positions, overlapping spheres (gap below `-initial_contact_gap`), and
/// [`SdError::Diverged`] if an overlap exceeds [`DemParams::max_overlap`] during the run.
pub fn simulate_breakup(
    positions_in_a: &[[f64; 3]],
    params: &DemParams,
    ramp: &ShearRamp,
    observer: &mut dyn FnMut(&DemProgress) -> ControlFlow<()>,
) -> Result<BreakupResult, SdError> {
    simulate::run(positions_in_a, params, ramp, observer)
}
