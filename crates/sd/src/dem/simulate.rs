//! The shear-ramp protocol around the time step: stress schedule, breakup detection, the
//! stable-distribution criterion, history and snapshots.

use super::params::{DemParams, ShearRamp};
use super::result::{BreakupResult, DemProgress, HistoryRow, Phase, Snapshot};
use super::state::DemState;
use crate::error::SdError;
use std::ops::ControlFlow;

fn sizes(fragments: &[Vec<usize>]) -> Vec<usize> {
    fragments.iter().map(Vec::len).collect()
}

fn row(
    state: &DemState,
    fragments: &[Vec<usize>],
    time: f64,
    stress: f64,
    strain: f64,
) -> HistoryRow {
    let (rg, rg_largest) = state.gyration(fragments);
    HistoryRow {
        time,
        stress,
        strain,
        rg_over_a: rg,
        rg_largest_over_a: rg_largest,
        coordination: state.coordination(),
        fragments: fragments.len(),
        largest_fragment: fragments[0].len(),
    }
}

fn snapshot(state: &DemState, fragments: &[Vec<usize>], time: f64, stress: f64) -> Snapshot {
    let mut fragment_of = vec![0u32; state.len()];
    for (label, f) in fragments.iter().enumerate() {
        for &k in f {
            fragment_of[k] = label as u32;
        }
    }
    Snapshot {
        time,
        stress,
        positions: state.x.clone(),
        fragment_of,
    }
}

/// A split of the bond graph waiting for its confirmation as the first breakup.
struct Pending {
    step: usize,
    time: f64,
    stress: f64,
    sizes: Vec<usize>,
    row: HistoryRow,
    snapshot: Snapshot,
}

/// See [`super::simulate_breakup`].
pub(crate) fn run(
    positions_in_a: &[[f64; 3]],
    params: &DemParams,
    ramp: &ShearRamp,
    observer: &mut dyn FnMut(&DemProgress) -> ControlFlow<()>,
) -> Result<BreakupResult, SdError> {
    params.validate()?;
    ramp.validate()?;
    let unit = ramp.unit_gradient()?;
    let mut state = DemState::new(positions_in_a, params)?;
    let dt = params.dt;
    let max_steps = (ramp.max_time / dt).ceil() as usize;

    let mut frags = state.fragments();
    let mut out = BreakupResult {
        critical_stress: None,
        breakup_time: None,
        history: vec![row(&state, &frags, 0.0, ramp.stress_at(0.0), 0.0)],
        fragments_first: Vec::new(),
        fragments_final: Vec::new(),
        snapshots: vec![snapshot(&state, &frags, 0.0, ramp.stress_at(0.0))],
        steps: 0,
        restructuring_events: 0,
        bonds_broken: 0,
        plastic_slips: 0,
        equilibrium: false,
        stopped_early: false,
        far_field_refreshes: 0,
    };
    // A run that starts in pieces has its "first breakup" at t = 0.
    let mut held: Option<f64> = None;
    let mut last_sizes = sizes(&frags);
    if frags.len() > 1 {
        held = Some(ramp.stress_at(0.0));
        out.critical_stress = held;
        out.breakup_time = Some(0.0);
        out.fragments_first = last_sizes.clone();
    }
    let mut stable = 0usize;
    let mut pending: Option<Pending> = None;
    let mut strain = 0.0;
    let mut stress = ramp.stress_at(0.0);
    let mut grad = [[0.0; 3]; 3];
    for step in 0..max_steps {
        let t = step as f64 * dt;
        stress = held.unwrap_or_else(|| ramp.stress_at(t));
        let gdot = stress / params.viscosity;
        for (g, u) in grad.iter_mut().zip(&unit) {
            for (gi, ui) in g.iter_mut().zip(u) {
                *gi = gdot * ui;
            }
        }
        let counts = state.step(&grad)?;
        strain += gdot * dt;
        out.steps = step + 1;
        out.restructuring_events += counts.formed;
        out.bonds_broken += counts.broken;
        out.plastic_slips += counts.slips;
        let t_end = out.steps as f64 * dt;
        let changed = counts.formed > 0 || counts.broken > 0;
        if changed {
            frags = state.fragments();
        }
        let now = sizes(&frags);
        match (held, &pending) {
            (None, None) if frags.len() > 1 => {
                pending = Some(Pending {
                    step: out.steps,
                    time: t_end,
                    stress,
                    sizes: now.clone(),
                    row: row(&state, &frags, t_end, stress, strain),
                    snapshot: snapshot(&state, &frags, t_end, stress),
                });
            }
            (None, Some(_)) if frags.len() == 1 => pending = None,
            (None, _) => {}
            (Some(_), _) => {
                if now == last_sizes {
                    stable += 1;
                } else {
                    stable = 0;
                    last_sizes = now.clone();
                }
            }
        }
        if let Some(p) = pending.take_if(|p| out.steps >= p.step + ramp.confirm_steps) {
            held = Some(p.stress);
            out.critical_stress = Some(p.stress);
            out.breakup_time = Some(p.time);
            out.fragments_first = p.sizes;
            out.history.push(p.row);
            out.snapshots.push(p.snapshot);
            // The hold counts from the present distribution.
            last_sizes = now;
            stable = 0;
        }
        let done = held.is_some() && stable >= ramp.hold_steps_stable;
        if ramp.snapshot_every > 0 && out.steps % ramp.snapshot_every == 0 && !done {
            out.snapshots.push(snapshot(&state, &frags, t_end, stress));
        }
        if done {
            out.equilibrium = true;
            break;
        }
        if out.steps % ramp.record_every == 0 {
            out.history.push(row(&state, &frags, t_end, stress, strain));
            let progress = DemProgress {
                step: out.steps,
                time: t_end,
                max_time: ramp.max_time,
                stress,
                phase: if held.is_some() {
                    Phase::Hold
                } else {
                    Phase::Ramp
                },
                fragments: frags.len(),
                bonds: state.bonds.len(),
                stable_steps: stable,
            };
            if observer(&progress).is_break() {
                out.stopped_early = true;
                break;
            }
        }
    }
    let t_end = out.steps as f64 * dt;
    if out.history.last().map(|r| r.time) != Some(t_end) {
        out.history.push(row(&state, &frags, t_end, stress, strain));
    }
    if out.snapshots.last().map(|s| s.time) != Some(t_end) {
        out.snapshots.push(snapshot(&state, &frags, t_end, stress));
    }
    out.fragments_final = sizes(&frags);
    if out.critical_stress.is_none() {
        out.fragments_first.clear();
    }
    out.far_field_refreshes = state.far_field_refreshes;
    Ok(out)
}
