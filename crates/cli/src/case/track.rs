//! `[track]`: the tracers (paper section 2.1). Checked by `stages::track::TrackSettings::resolve`.

use serde::{Deserialize, Serialize};

/// `[track]`: how many tracers, for how long, with which integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackSection {
    /// Number of tracers, placed uniformly at random in the fluid at the first flow step
    /// (default 1900, the paper's), in 1 ..= 10^7.
    pub tracers: usize,
    /// Duration in rotor revolutions (`2 pi / |omega|` of the fastest zone; default 2, the
    /// paper's), > 0 and at most 1000.
    pub periods: f64,
    /// Time integrator: "euler" (default, the paper's), "rk2" (Heun) or "rk4".
    pub scheme: String,
    /// Seed of the initial positions (default 2022).
    pub seed: u64,
    /// Record interval and tracking time step, s; 0 (default) = the flow file's step. Each
    /// record is `substeps` steps of the scheme.
    pub dt: f64,
    /// Scheme steps per record interval, in 1 ..= 1000 (default 1).
    pub substeps: usize,
    /// How far inside the wall a tracer that left the fluid is put back, as a fraction of the
    /// domain's bounding-box diagonal, in (0, 0.01) (default 1e-6).
    pub wall_offset: f64,
}

impl Default for TrackSection {
    fn default() -> Self {
        Self {
            tracers: 1900,
            periods: 2.0,
            scheme: "euler".into(),
            seed: 2022,
            dt: 0.0,
            substeps: 1,
            wall_offset: 1e-6,
        }
    }
}

/// The commented `[track]` part of the default case.
pub fn track_case_toml() -> String {
    let d = TrackSection::default();
    format!(
        r#"[track]
# Tracers advected through the stored (or in-process) flow: positions, stress mu*gdot, lambda.
tracers = {tracers}                # placed uniformly at random in the fluid (seeded)
periods = {periods:?}                 # duration in rotor revolutions
scheme = "{scheme}"              # "euler" (paper), "rk2" or "rk4"
seed = {seed}                   # seed of the initial positions
dt = {dt:?}                       # record interval / time step, s; 0 = the flow's step
substeps = {substeps}                 # scheme steps per record interval
wall_offset = {wall_offset:e}            # put-back distance inside a wall, fraction of the domain diagonal
"#,
        tracers = d.tracers,
        periods = d.periods,
        scheme = d.scheme,
        seed = d.seed,
        dt = d.dt,
        substeps = d.substeps,
        wall_offset = d.wall_offset,
    )
}
