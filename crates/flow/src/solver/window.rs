//! A matrix pattern that stays the same over a window of rotor angles, so that consecutive rotor
//! positions or time steps reuse one symbolic analysis (and its fill-reducing ordering).
//!
//! Across a sliding interface a rotor cell couples to the stator cells its face overlaps, and
//! these pairs change as the rotor turns: with a pattern of exactly the current couplings
//! nearly every new position needs a new symbolic analysis of the coupled matrix and of the
//! pressure Laplacian. [`PatternWindow`] adds blocks for every pair of cells that overlaps at
//! any rotor angle within `WINDOW_FACES` rotor-face widths of the angle it was centred on;
//! the assembly never writes them, so they hold zeros and the matrix is the same. While the
//! pose stays inside the window the pattern, hence the analysis, is reused; a pose outside it
//! re-centres the window there. The window changes the pattern only, never a matrix value.

use std::f64::consts::TAU;

use super::links::Links;
use super::pattern::BlockPattern;
use super::stokes::PoseOperators;
use crate::mesh::{Mesh, Pose, SlidingInterface};

/// Half-width of the window in rotor-face widths of each interface.
const WINDOW_FACES: f64 = 2.0;

/// Part of the window's width, in half-widths, kept behind a rotor that left the window through
/// one end and is re-centred just beyond it: a sweep goes on the way it went, so the rest of the
/// window lies ahead and lasts 1.8 half-widths of travel instead of one.
const TRAIL: f64 = 0.2;

/// The window's cell pairs and the rotor angles it covers.
#[derive(Debug, Clone, Default)]
pub struct PatternWindow {
    /// Sorted `[rotor cell, stator cell]` pairs coupled somewhere in the window.
    pairs: Vec<[usize; 2]>,
    /// Per interface, the rotor angles `[low, high]` the window covers, rad.
    range: Vec<[f64; 2]>,
    /// The pattern of the last pose, whose structure every pose of the window shares.
    pattern: Option<BlockPattern>,
}

/// Whether `[a0, a1)` and `[b0, b1)` intersect on the circle (both shorter than a turn).
fn overlaps(a: [f64; 2], b: [f64; 2]) -> bool {
    let shift = (a[0] - b[0]).div_euclid(TAU) * TAU;
    let (a0, a1) = (a[0] - shift, a[1] - shift);
    [-TAU, 0.0, TAU]
        .iter()
        .any(|k| a0 + k < b[1] && b[0] < a1 + k)
}

/// Cell pairs of interface `itf` that overlap at some rotor angle in `[low, high]`.
fn pairs_in(mesh: &Mesh, itf: &SlidingInterface, low: f64, high: f64, out: &mut Vec<[usize; 2]>) {
    for (r, ri) in itf.rotor_intervals.iter().enumerate() {
        let swept = [ri[0] + low, ri[1] + high];
        let rotor_cell = mesh.faces[itf.rotor_faces[r]].owner;
        for (s, si) in itf.stator_intervals.iter().enumerate() {
            if overlaps(swept, *si) {
                out.push([rotor_cell, mesh.faces[itf.stator_faces[s]].owner]);
            }
        }
    }
}

impl PatternWindow {
    /// Whether every interface of `pose` lies inside the window.
    fn covers(&self, mesh: &Mesh, pose: &Pose) -> bool {
        self.range.len() == mesh.interfaces.len()
            && mesh.interfaces.iter().zip(&self.range).all(|(itf, r)| {
                let a = pose.zone_angles[itf.rotor_zone];
                r[0] <= a && a <= r[1]
            })
    }

    /// Centres the window on `pose`; where a rotor has just left the window through one end
    /// (by less than a half-width), most of the new window lies ahead of it (see [`TRAIL`]).
    fn centre(&mut self, mesh: &Mesh, pose: &Pose) {
        let previous = std::mem::take(&mut self.range);
        self.pairs.clear();
        self.pattern = None;
        for (i, itf) in mesh.interfaces.iter().enumerate() {
            let a = pose.zone_angles[itf.rotor_zone];
            let half = WINDOW_FACES * TAU / itf.rotor_intervals.len().max(1) as f64;
            let (low, high) = match previous.get(i) {
                Some(&[_, hi]) if a > hi && a - hi < half => {
                    (a - TRAIL * half, a + (2.0 - TRAIL) * half)
                }
                Some(&[lo, _]) if a < lo && lo - a < half => {
                    (a - (2.0 - TRAIL) * half, a + TRAIL * half)
                }
                _ => (a - half, a + half),
            };
            pairs_in(mesh, itf, low, high, &mut self.pairs);
            self.range.push([low, high]);
        }
        self.pairs.sort_unstable();
        self.pairs.dedup();
    }

    /// The operators of `pose`, their pattern extended to the window (re-centred on `pose`
    /// when it lies outside).
    pub fn operators(&mut self, mesh: &Mesh, pose: &Pose) -> PoseOperators {
        if !self.covers(mesh, pose) {
            self.centre(mesh, pose);
        }
        let links = Links::new(mesh, pose);
        // Inside the window the structure is the same for every pose (the links' pairs lie
        // within the window's): build it once, then only place each pose's links in it.
        let pattern = self
            .pattern
            .as_ref()
            .and_then(|p| BlockPattern::in_structure_of(p, &links))
            .unwrap_or_else(|| BlockPattern::with_extra_blocks(&links, &self.pairs));
        self.pattern = Some(pattern.clone());
        PoseOperators::with_pattern(links, pattern)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::CouetteGeometry;

    #[test]
    fn circular_overlap_wraps_around() {
        assert!(overlaps([6.2, 6.4], [0.0, 0.2]));
        assert!(overlaps([-0.1, 0.1], [6.2, TAU]));
        assert!(!overlaps([0.1, 0.2], [0.3, 0.4]));
        assert!(!overlaps([0.1, 0.2], [6.0, 6.2]));
        assert!(overlaps([0.1 + TAU, 0.2 + TAU], [0.15, 0.3]));
    }

    /// Inside the window every pose has the same pattern, which holds all of its couplings;
    /// leaving the window re-centres it.
    #[test]
    fn the_pattern_stays_within_the_window_and_holds_every_coupling() {
        let mesh = CouetteGeometry::default().mesh().unwrap();
        let rotor = mesh.interfaces[0].rotor_zone;
        let width = TAU / mesh.interfaces[0].rotor_intervals.len() as f64;
        let mut window = PatternWindow::default();
        let mut angles = vec![0.0; mesh.zones.len()];
        let mut first: Option<BlockPattern> = None;
        for k in 0..8 {
            angles[rotor] = 0.23 * width * k as f64;
            let pose = mesh.pose(&angles);
            let ops = window.operators(&mesh, &pose);
            let exact = BlockPattern::new(&ops.links);
            // Every coupling of the pose is in the extended pattern.
            for c in 0..ops.links.n_cells() {
                for r in exact.blocks_of(c) {
                    assert!(ops.pattern.blocks_of(c).binary_search(r).is_ok());
                }
            }
            let first = first.get_or_insert_with(|| ops.pattern.clone());
            // 8 steps of 0.23 face widths stay within 2 widths of the first pose.
            assert!(first.same_structure(&ops.pattern), "step {k}");
        }
        angles[rotor] = 3.0 * width;
        let pose = mesh.pose(&angles);
        let moved = window.operators(&mesh, &pose);
        assert!(!first.unwrap().same_structure(&moved.pattern));
    }

    /// A sweep re-centres the window ahead of the rotor, either way it turns: 60 steps of 0.23
    /// face widths (13.8 widths) take 5 windows (2 widths, then 3.6 each), where centring on
    /// the rotor would take 7; every pose's couplings stay in the pattern.
    #[test]
    fn a_sweep_re_centres_the_window_ahead() {
        let mesh = CouetteGeometry::default().mesh().unwrap();
        let rotor = mesh.interfaces[0].rotor_zone;
        let width = TAU / mesh.interfaces[0].rotor_intervals.len() as f64;
        for direction in [1.0, -1.0] {
            let mut window = PatternWindow::default();
            let mut angles = vec![0.0; mesh.zones.len()];
            let mut windows = 0;
            let mut last: Option<BlockPattern> = None;
            for k in 0..60 {
                angles[rotor] = direction * 0.23 * width * k as f64;
                let ops = window.operators(&mesh, &mesh.pose(&angles));
                let exact = BlockPattern::new(&ops.links);
                for c in 0..ops.links.n_cells() {
                    for r in exact.blocks_of(c) {
                        assert!(ops.pattern.blocks_of(c).binary_search(r).is_ok());
                    }
                }
                if !last
                    .as_ref()
                    .is_some_and(|p| p.same_structure(&ops.pattern))
                {
                    windows += 1;
                }
                last = Some(ops.pattern);
            }
            assert_eq!(windows, 5, "direction {direction}");
        }
    }
}
