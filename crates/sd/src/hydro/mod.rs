//! Stokesian dynamics (FTS) of equal rigid spheres in an imposed linear flow (Durlofsky, Brady &
//! Bossis 1987; Brady & Bossis 1988), with the two-sphere resistance functions of Jeffrey &
//! Onishi (1984) and Jeffrey (1992) computed by the crate.
//!
//! # The model
//!
//! `N` spheres of radius `a` in a fluid of viscosity `mu`, imposed flow
//! `u_inf(x) = grad_u . x` with strain rate `E_inf` and angular velocity `Omega_inf`. The
//! hydrodynamic forces, torques and stresslets on the spheres are
//!
//! ```text
//! (F, T, S) = R . (U_inf - U, Omega_inf - Omega, E_inf),
//! R = M_inf^-1 + sum_pairs (R_2B,exact - R_2B,inf),
//! ```
//!
//! `M_inf` the far-field FTS grand mobility (every pair, truncated at the stresslet, with the
//! Faxen corrections), `R_2B,exact` the exact two-sphere resistance matrix and `R_2B,inf` the
//! inverse of the two-sphere `M_inf`. `R` is `11N x 11N`, symmetric positive definite. Without
//! inertia the hydrodynamic force and torque balance the external ones, which gives the
//! mobility problem solved in [`mobility_problem`].
//!
//! # Where each piece lives
//!
//! - [`resistance_functions`]: the 22 scalars `XA_11 ... ZM_12` of two equal spheres (JO
//!   recurrences, far-field series in its singular-subtracted form, near-contact asymptotics).
//! - [`two_sphere`]: the 22x22 two-sphere resistance matrix from those scalars (Kim & Karrila
//!   tensor forms), and back.
//! - [`far_field`]: `M_inf` (Rotne-Prager with the stresslet couplings and Faxen terms).
//! - [`lubrication`]: the tabulated pair correction `R_2B,exact - R_2B,inf`, its cutoff.
//! - [`grand_resistance`]: `R`, its factorisation, far-field and lubrication refreshed
//!   separately, buffers reused across time steps; between factorisations the rotating-frame
//!   mode (`GrandResistance::follow`: far field turned with the agglomerate, lubrication exact,
//!   conjugate gradients preconditioned by the last factor).
//! - [`mobility_problem`]: the physical-units API (`solve_mobility`, `StokesianSystem`).
//!
//! # Conventions
//!
//! - Internally lengths are in radii and the viscosity is one (physics.md section 10); the
//!   public API in [`mobility_problem`] takes and returns SI.
//! - Unknowns are ordered rigid-body first (sphere `alpha`: `6 alpha .. 6 alpha + 6`, velocity
//!   then angular velocity), strains after (`6N + 5 alpha .. 6N + 5 alpha + 5`).
//! - Strains and stresslets are stored by five components on the orthonormal basis of
//!   [`strain_basis`]: `(xx - yy)/sqrt 2`, `(xy + yx)/sqrt 2`, `(xz + zx)/sqrt 2`,
//!   `(yz + zy)/sqrt 2`, `(2 zz - xx - yy)/sqrt 6`, so that `S : E` is a dot product and the
//!   matrices stay symmetric.
//! - `F`, `T`, `S` in `R` are exerted by the fluid on the spheres; the stresslet of an isolated
//!   sphere is `(20/3) pi mu a^3 E_inf`.
//!
//! # Validation (tests beside the code)
//!
//! The resistance functions against the independent reference table (`../shared/reference`),
//! the rotlet-image solution of X^C and the lubrication constants; `M_inf` against the exact
//! two-sphere functions at large separations; a single sphere in a linear flow; two spheres
//! against the exact two-sphere motion; symmetry and positive definiteness of `R` for random
//! agglomerates with contacts at `l_0 = 0.00165 a`; a rigid doublet in shear (Jeffery orbit,
//! effective aspect ratio 1.98).

pub mod far_field;
pub mod grand_resistance;
pub mod lubrication;
pub mod mobility_problem;
pub mod resistance_functions;
pub mod strain_basis;
pub mod two_sphere;

pub use grand_resistance::{GrandResistance, HydroParams, Parallelism, UpdateInfo};
pub use mobility_problem::{solve_mobility, MobilitySolution, StokesianSystem};
pub use resistance_functions::{
    Pair, ResistanceScalars, ScalarFunction, SeriesCoefficients, TwoSphereResistance,
};
