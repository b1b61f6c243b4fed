//! What a breakup simulation returns and reports while it runs.

/// One row of the time history, recorded every [`ShearRamp::record_every`](super::ShearRamp)
/// steps (and at the start, the first breakup and the end).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryRow {
    /// Simulated time, s.
    pub time: f64,
    /// Imposed stress `mu gdot` of the step that ended at `time`, Pa (explicit Euler: the flow
    /// at the start of that step, `stress_at(time - dt)` on the ramp).
    pub stress: f64,
    /// Accumulated generalised strain `int gdot dt` (dimensionless).
    pub strain: f64,
    /// Radius of gyration of all spheres about their centre of mass, over `a` (the paper's
    /// definition, section 3.2: root-mean-square distance of the centres). After a breakup it
    /// includes the separating fragments.
    pub rg_over_a: f64,
    /// Radius of gyration of the largest fragment alone, over `a`.
    pub rg_largest_over_a: f64,
    /// Mean coordination number: bonds per sphere, `2 B / N`.
    pub coordination: f64,
    /// Number of fragments (connected components of the bond graph).
    pub fragments: usize,
    /// Size of the largest fragment (spheres).
    pub largest_fragment: usize,
}

/// Positions at one instant, for visualisation (OVITO, ParaView) and analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Simulated time, s.
    pub time: f64,
    /// Imposed stress, Pa.
    pub stress: f64,
    /// Sphere centres in units of `a`, in the frame of the imposed flow (origin at the initial
    /// centre of mass).
    pub positions: Vec<[f64; 3]>,
    /// The fragment of each sphere: fragments numbered `0, 1, ...` by decreasing size (ties by
    /// smallest sphere index), so fragment 0 is the largest.
    pub fragment_of: Vec<u32>,
}

/// The outcome of [`simulate_breakup`](super::simulate_breakup).
#[derive(Clone, Debug, PartialEq)]
pub struct BreakupResult {
    /// Stress at the first breakup, Pa: the imposed stress of the step at whose end the bond
    /// graph split into more than one component, for good (it did not heal back to one within
    /// [`ShearRamp::confirm_steps`](super::ShearRamp)). `None` if none happened before
    /// `max_time` (or before the observer stopped the run).
    pub critical_stress: Option<f64>,
    /// Time of the first breakup, s.
    pub breakup_time: Option<f64>,
    /// The time history (see [`HistoryRow`]).
    pub history: Vec<HistoryRow>,
    /// Fragment sizes right after the first breakup (at `breakup_time`), descending (empty if
    /// none).
    pub fragments_first: Vec<usize>,
    /// Fragment sizes at the end of the run, descending (at equilibrium when `equilibrium`).
    pub fragments_final: Vec<usize>,
    /// Snapshots: the start, right after the first breakup, every `snapshot_every` steps, the
    /// end (in time order).
    pub snapshots: Vec<Snapshot>,
    /// Time steps taken.
    pub steps: usize,
    /// Contacts formed during the run (bonds that did not exist at the start, including
    /// re-formed ones): restructuring closes loops in the initially isostatic (tree) structure,
    /// which is what raises the coordination number above 2.
    pub restructuring_events: usize,
    /// Bonds broken during the run (past the JKR pull-off overlap).
    pub bonds_broken: usize,
    /// Bond-steps with a spring at its plastic limit (sliding, rolling or twisting slip).
    pub plastic_slips: u64,
    /// Whether the run ended on the stable-distribution criterion (fragment sizes unchanged for
    /// `hold_steps_stable` steps after the first breakup).
    pub equilibrium: bool,
    /// Whether the observer stopped the run ([`std::ops::ControlFlow::Break`]).
    pub stopped_early: bool,
    /// Far-field refreshes of the grand resistance matrix.
    pub far_field_refreshes: usize,
}

/// Which part of the protocol a run is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The stress rises linearly; no breakup yet.
    Ramp,
    /// After the first breakup: the stress is held, waiting for a stable fragment distribution.
    Hold,
}

/// Progress of a run, passed to the observer every `record_every` steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemProgress {
    /// Steps taken so far.
    pub step: usize,
    /// Simulated time, s.
    pub time: f64,
    /// Longest simulated time of the run, s (for an ETA; the run usually ends earlier).
    pub max_time: f64,
    /// Imposed stress of the step that ended at `time`, Pa (as in [`HistoryRow::stress`]).
    pub stress: f64,
    /// The phase of the protocol.
    pub phase: Phase,
    /// Number of fragments.
    pub fragments: usize,
    /// Number of bonds.
    pub bonds: usize,
    /// In the hold phase: steps the fragment distribution has been unchanged; 0 in the ramp.
    pub stable_steps: usize,
}
