//! Modified quadratic Shepard interpolation of scattered 2D data (QSHEP2D).
//!
//! Sources: R. J. Renka, "Multivariate interpolation of large sets of scattered data", ACM TOMS
//! 14 (1988) 139-148, and Algorithm 660, QSHEP2D, ACM TOMS 14 (1988) 149-150; W. I. Thacker et
//! al., "Algorithm 905: SHEPPACK", ACM TOMS 37 (2010) 34. Used by the paper (section 2.1) to
//! interpolate the flow field at the tracers; `physics.md` section 3.
//!
//! # The interpolant
//!
//! ```text
//! Q(p) = sum_k W_k(p) Q_k(p) / sum_k W_k(p)
//! W_k(p) = ((R_w,k - d_k)_+ / (R_w,k d_k))^2,      d_k = |p - x_k|
//! Q_k(p) = f_k + a1 dx^2 + a2 dx dy + a3 dy^2 + a4 dx + a5 dy,   (dx, dy) = p - x_k
//! ```
//!
//! - `R_w,k` reaches the `nw` nearest nodes (default 19): the distance of the first neighbour
//!   past them, ties kept whole (`neighbours.rs`).
//! - `Q_k` interpolates `f_k` and fits the `nq` nearest nodes (default 13) by weighted least
//!   squares with QSHEP2D's weights `((R_q - d)_+ / (R_q d))^2`, through a Givens QR of the
//!   column-scaled system and QSHEP2D's fallback when it is ill conditioned (more nodes, then
//!   damped second derivatives; `fit.rs` documents exactly what is done and how it differs).
//! - `Q` interpolates the data, reproduces quadratic polynomials exactly (every `Q_k` is then the
//!   polynomial itself), and is C1; the gradient is analytic (`evaluate.rs`).
//!
//! # Design
//!
//! - [`ShepardGeometry`] holds everything that depends on node positions only: the k-d tree
//!   (kiddo), the weight radii, the "which disks contain p" search (`support.rs`) and the nodal
//!   fits as *linear operators on the data*, `a = sum_i op_i (f_i - f_k)`, each computed the
//!   first time a query touches its node and then kept (`OnceLock`, thread-safe).
//! - [`ShepardField`] puts value columns (node-major) on an `Arc` of a geometry and caches the
//!   coefficients per node, in a flat arena reused from step to step (`arena.rs`: no allocation
//!   per node, invalidated in O(1) by an epoch stamp). A new time step on a fixed node set is
//!   [`ShepardField::with_values`], or in place [`ShepardField::set_values`] (no allocation):
//!   no search and no factorisation is repeated.
//! - Nodes are stored internally in Z-order (`locality.rs`) so that the ~20 fits a query reads,
//!   and the neighbour values each fit reads, sit close in memory whatever order the caller used;
//!   every index the API takes or reports (errors included) is the caller's.
//! - The nearest neighbours found for the weight radii at build are kept and serve as the first
//!   search of each fit, so a lazy fit usually needs no tree query.
//! - Both are immutable to their users and `Sync`: query from many rayon tasks at once; results do
//!   not depend on the thread count (every sum runs in an order fixed by the node indices).
//! - The interpolant lives in its own coordinates. For a rotor zone, build it once in the rotor
//!   frame and rotate each query point (and rotate back the vector outputs) in the caller:
//!   [`crate::field`] does exactly that.
//! - Errors ([`crate::TrackError`]): parameter ranges, too few, duplicate, non-finite or collinear
//!   nodes at build; a point outside every weight disk (QSHEP2D returns 0 there; here it is an
//!   error, since a tracer there has left the data), or a locally singular fit, at query time.
//!
//! # Example
//!
//! ```
//! use track::shepard::{ShepardField, ShepardParams};
//!
//! // 400 scattered nodes with two columns: f = x y and g = 1 - x^2.
//! let points: Vec<[f64; 2]> = (0..400)
//!     .map(|i| [((i * 37) % 400) as f64 / 400.0, ((i * 91) % 397) as f64 / 397.0])
//!     .collect();
//! let values: Vec<f64> = points.iter().flat_map(|p| [p[0] * p[1], 1.0 - p[0] * p[0]]).collect();
//! let field = ShepardField::build(points, values, 2, ShepardParams::default())?;
//! let s = field.evaluate_with_gradient([0.3, 0.6])?;
//! // Quadratics are reproduced to rounding, value and gradient.
//! assert!((s.values[0] - 0.18).abs() < 1e-12 && (s.gradients[1][0] + 0.6).abs() < 1e-11);
//! // The next time step: same nodes, new values, fits reused.
//! let next = field.with_values(vec![1.0; 800])?;
//! assert!((next.evaluate([0.5, 0.5])?[0] - 1.0).abs() < 1e-14);
//! # Ok::<(), track::TrackError>(())
//! ```

mod arena;
mod evaluate;
mod field;
mod fit;
mod geometry;
mod givens;
mod locality;
mod neighbours;
mod params;
mod support;

pub use evaluate::Sample;
pub use field::ShepardField;
pub use fit::FitInfo;
pub use geometry::ShepardGeometry;
pub use params::{ShepardParams, LMAX};

#[cfg(test)]
mod tests;
