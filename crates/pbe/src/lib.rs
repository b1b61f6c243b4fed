//! Fragmentation population balance (Frungieri et al. 2022, eqs. 12-13):
//!
//! ```text
//! dn_p/dt = -f(p) n_p + sum_{q > p} beta(p, q) f(q) n_q,   p = 1 .. P
//! ```
//!
//! `n_p` is the number concentration of agglomerates of `p` primary particles, `f(p)` the breakup
//! frequency of class `p` (1/s) and `beta(p, q)` the number of fragments of size `p` born when an
//! agglomerate of size `q` breaks.
//!
//! - [`kernel`]: the fragment distributions `beta` (the paper's ternary kernel, binary uniform, or
//!   any user table), compiled to a sparse operator so the right-hand side costs O(P) for the
//!   ternary kernel.
//! - [`rates`]: breakup frequencies given directly or built from a critical-stress law and a
//!   tabulated breakup frequency `F(sigma)`.
//! - [`ode`]: the general-purpose variable-step, variable-order Adams-Moulton integrator.
//! - [`exact`]: the exact solution of the linear triangular system by uniformization.
//! - [`solve`](mod@solve): the driver tying them together, with moments and the mass balance.

pub mod error;
pub mod exact;
pub mod kernel;
pub mod moments;
pub mod ode;
pub mod rates;
mod simd;
pub mod solve;

pub use error::PbeError;
pub use kernel::{Kernel, KernelTable};
pub use moments::Moments;
pub use rates::{CriticalStressLaw, FrequencyTable, Interpolation, OutOfRange, RatesReport};
pub use solve::{solve, Method, PbeProblem, PbeSolution, SolveInfo};
