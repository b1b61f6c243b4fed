//! Analysis of a DEM campaign (paper section 3.2, Figs. 7-9): pure functions of the runs'
//! results, no files.
//!
//! - [`fit_power_law`]: `sigma_cr = C (Rg/a)^q` per Hamaker constant by least squares in log-log,
//!   with Student-t confidence intervals for `q` and `C` (Fig. 7).
//! - [`fr_collapse`]: `Fr = sigma_cr / (A_H / a^3)` of all Hamaker constants fitted as one power
//!   law, with the offset of each group from it and an F test of one curve against one per
//!   group (Fig. 8, eq. 11).
//! - [`largest_fragment_pdf`]: the distribution of `max(P_frag) / P_parent` in five classes of
//!   width 0.2, after the first breakup or at equilibrium (Fig. 9).
//! - [`student_t`]: the t and F distributions behind the intervals and the test.

mod collapse;
mod fragments;
mod power_law;
pub mod student_t;

pub use collapse::{fr_collapse, fragmentation_numbers, FrCollapse, HamakerGroup};
pub use fragments::{fragment_class, largest_fragment_pdf, FragmentPdf, FRAGMENT_CLASSES};
pub use power_law::{fit_power_law, Interval, PowerLawFit};
