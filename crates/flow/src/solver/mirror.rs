//! The mixer's symmetries in time, as warm starts.
//!
//! With a left-right symmetric chamber, identical rotors turning in opposite directions at the
//! same speed and tip angles summing to a multiple of 90 degrees (the default mixer), the
//! inertia-free flow a quarter turn later is the mirror image (`x -> -x`) of the flow now:
//! reflection maps the chamber onto itself and each rotor, with its turning direction, onto
//! the other ([`QuarterTurnMirror`]). With a chamber also symmetric top-bottom and tip angles a
//! quarter turn apart (the default mixer too), the flow at a quarter turn minus the time is the
//! point reflection of the flow now, reversed ([`ReversedReflection`]). When the mesh has the
//! same symmetry cell for cell (the mixer's does when its rotor ray count is a multiple of 4),
//! the image of a converged state is a guess for the other position that is off only by the
//! tolerance and round-off: a solve from it converges in a few iterations to the same
//! tolerance as any other position.

use super::assemble::State;
use crate::mesh::{Mesh, Point, Pose};

/// The cell map between a pose and its mirror image a quarter turn later.
#[derive(Debug, Clone, PartialEq)]
pub struct QuarterTurnMirror {
    /// `cell[c]`: the cell of the later pose that is the mirror image of cell `c`.
    pub cell: Vec<usize>,
    /// The quarter turn, s.
    pub quarter: f64,
}

impl QuarterTurnMirror {
    /// The mirror map of `mesh` if it has the symmetry: three zones (the stator and two rotors
    /// turning at opposite speeds), and every cell's centroid, mirrored, on a distinct cell of
    /// the pose a quarter turn later (within 1e-9 of the domain's size), of the other rotor's
    /// zone, with the same area. `None` otherwise.
    pub fn new(mesh: &Mesh) -> Option<Self> {
        let quarter = quarter_turn(mesh)?;
        let cell = image_cells(mesh, quarter, |x| [-x[0], x[1]])?;
        Some(Self { cell, quarter })
    }

    /// The mirror image of `state` (the flow at some time) on the pose a quarter turn later:
    /// the velocity's x component changes sign, and the pressure is shifted so that cell 0,
    /// where a closed domain's pressure is pinned, keeps the value it had.
    pub fn state(&self, state: &State) -> State {
        image_state(&self.cell, state, |u| [-u[0], u[1]], 1.0)
    }
}

/// The time-reversed point reflection of a twin-rotor mixer: with a chamber symmetric under
/// `(x, y) -> (-x, -y)` (left-right and top-bottom, the default mixer's) and the rotors of
/// [`QuarterTurnMirror`], the flow at time `quarter - t` is the point reflection of the flow
/// at `t` run backwards.
///
/// Point reflection maps each rotor onto the other, turning the same way; reversing every
/// velocity (the inertia-free power-law flow does not change but for its sign, as the viscosity
/// depends on the magnitude of the strain rate only) restores the turning directions, and a
/// two-wing rotor's tip at angle `a` lands at `a + pi`, the same tips. So `u'(x) = u(-x)` and
/// `p'(x) = -p(-x)`, half a quarter turn apart at the middle: with the quarter-turn mirror,
/// the positions of an eighth of a turn (`0 ..= quarter / 2`) give every other guess of the
/// half-turn.
#[derive(Debug, Clone, PartialEq)]
pub struct ReversedReflection {
    /// `cell[c]`: the cell of the pose at `quarter - t` that is the image of cell `c` at `t`.
    pub cell: Vec<usize>,
    /// The quarter turn, s.
    pub quarter: f64,
}

impl ReversedReflection {
    /// The map of `mesh` if it has the symmetry (as [`QuarterTurnMirror::new`], with each
    /// cell's centroid reflected through the origin). `None` otherwise.
    pub fn new(mesh: &Mesh) -> Option<Self> {
        let quarter = quarter_turn(mesh)?;
        let cell = image_cells(mesh, quarter, |x| [-x[0], -x[1]])?;
        Some(Self { cell, quarter })
    }

    /// The image of `state` (the flow at time `t`) on the pose at `quarter - t`: each velocity
    /// kept (reflected and reversed), the pressure reversed and shifted so that cell 0 keeps
    /// the value it had.
    pub fn state(&self, state: &State) -> State {
        image_state(&self.cell, state, |u| u, -1.0)
    }
}

/// `state` moved onto the image cells `cell`, each velocity through `velocity`, each pressure
/// times `pressure`, then shifted so that cell 0, where a closed domain's pressure is pinned,
/// keeps the value it had.
fn image_state(
    cell: &[usize],
    state: &State,
    velocity: impl Fn(Point) -> Point,
    pressure: f64,
) -> State {
    let mut out = State::zeros(cell.len());
    for (c, &q) in cell.iter().enumerate() {
        out.u[q] = velocity(state.u[c]);
        out.p[q] = pressure * state.p[c];
    }
    let shift = state.p[0] - out.p[0];
    out.p.iter_mut().for_each(|p| *p += shift);
    out
}

/// A quarter turn of `mesh`'s rotors, s, if it has three zones: a stator and two rotors turning
/// at opposite speeds.
fn quarter_turn(mesh: &Mesh) -> Option<f64> {
    if mesh.zones.len() != 3 {
        return None;
    }
    let omega: Vec<f64> = mesh.zones.iter().map(|z| z.omega).collect();
    if omega[0] != 0.0 || omega[1] == 0.0 || (omega[1] + omega[2]).abs() > 1e-12 * omega[1].abs() {
        return None;
    }
    Some(0.5 * std::f64::consts::PI / omega[1].abs())
}

/// For each cell at the reference pose, the cell of the pose a quarter turn later whose
/// centroid is `image` of its own (within 1e-9 of the domain's size), in the other rotor's zone
/// (the stator's for the stator), with the same area, each cell the image of one: `None` if
/// some cell has none.
fn image_cells(mesh: &Mesh, quarter: f64, image: impl Fn(Point) -> Point) -> Option<Vec<usize>> {
    let omega: Vec<f64> = mesh.zones.iter().map(|z| z.omega).collect();
    let now = Pose::new(mesh, &[0.0, 0.0, 0.0]);
    let later = Pose::new(mesh, &[0.0, omega[1] * quarter, omega[2] * quarter]);
    let (lo, hi) = mesh.nodes.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), x| {
            (
                [lo[0].min(x[0]), lo[1].min(x[1])],
                [hi[0].max(x[0]), hi[1].max(x[1])],
            )
        },
    );
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    // Cells of the later pose by centroid, on a grid of a typical cell's size.
    let h = (size * size / mesh.n_cells().max(1) as f64).sqrt();
    let key = |x: Point| ((x[0] / h).floor() as i64, (x[1] / h).floor() as i64);
    let mut grid = std::collections::HashMap::<(i64, i64), Vec<usize>>::new();
    for (c, &x) in later.cell_centroid.iter().enumerate() {
        grid.entry(key(x)).or_default().push(c);
    }
    let mut cell = vec![usize::MAX; mesh.n_cells()];
    let mut hit = vec![false; mesh.n_cells()];
    for (c, &x) in now.cell_centroid.iter().enumerate() {
        let m = image(x);
        let (i, j) = key(m);
        let (d, q) = (-1..=1)
            .flat_map(|di| (-1..=1).map(move |dj| (i + di, j + dj)))
            .filter_map(|k| grid.get(&k))
            .flatten()
            .map(|&q| {
                let y = later.cell_centroid[q];
                ((y[0] - m[0]).hypot(y[1] - m[1]), q)
            })
            .fold(
                (f64::INFINITY, usize::MAX),
                |a, b| if b.0 < a.0 { b } else { a },
            );
        if q == usize::MAX {
            return None;
        }
        let zone = [0, 2, 1][mesh.cell_zone[c]];
        let (va, vb) = (now.cell_volume[c], later.cell_volume[q]);
        if d > 1e-9 * size || hit[q] || mesh.cell_zone[q] != zone || (va - vb).abs() > 1e-9 * va {
            return None;
        }
        hit[q] = true;
        cell[c] = q;
    }
    Some(cell)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::MixerGeometry;

    /// `cell` is a permutation that swaps the rotor discs, and it holds at every time, not only
    /// at the reference pose it was found at: `image` of the centroid of each cell at t is the
    /// centroid of its image cell at `later(t)`, to round-off, with the same area.
    fn check_map(
        g: &MixerGeometry,
        mesh: &Mesh,
        cell: &[usize],
        image: impl Fn(Point) -> Point,
        later: impl Fn(f64) -> f64,
    ) {
        let mut seen = vec![false; mesh.n_cells()];
        for (c, &q) in cell.iter().enumerate() {
            assert!(!seen[q], "cell {q} is the image of two cells");
            seen[q] = true;
            assert_eq!(mesh.cell_zone[q], [0, 2, 1][mesh.cell_zone[c]]);
        }
        let size = g.lobe_radius();
        let at = |t: f64| -> Vec<f64> { mesh.zones.iter().map(|z| z.omega * t).collect() };
        for t in [0.0123, 0.3] {
            let (now, then) = (Pose::new(mesh, &at(t)), Pose::new(mesh, &at(later(t))));
            for (c, &q) in cell.iter().enumerate() {
                let (x, y) = (image(now.cell_centroid[c]), then.cell_centroid[q]);
                let d = (y[0] - x[0]).hypot(y[1] - x[1]);
                assert!(d < 1e-12 * size, "t = {t}, cell {c}: {d:e} m");
                let (va, vb) = (now.cell_volume[c], then.cell_volume[q]);
                // Round-off of the turned coordinates times a perimeter.
                assert!(
                    (va - vb).abs() <= 1e-14 * size * 4.0 * va.sqrt(),
                    "t = {t}, cell {c}"
                );
            }
        }
    }

    /// A state whose values name their cell.
    fn numbered(n: usize) -> State {
        let mut state = State::zeros(n);
        for c in 0..n {
            state.u[c] = [c as f64, 2.0 * c as f64];
            state.p[c] = 3.0 * c as f64;
        }
        state
    }

    /// The default mixer has the map (its rotor ray count `n_theta` is a multiple of 4); the
    /// mirror image of a state puts each value on the image cell, the x velocity reversed, the
    /// pressure level kept at cell 0.
    #[test]
    fn the_default_mixer_is_its_own_mirror_a_quarter_turn_later() {
        let g = MixerGeometry::default();
        assert_eq!(g.counts().n_theta % 4, 0);
        let mesh = g.mesh().unwrap();
        let m = QuarterTurnMirror::new(&mesh).expect("symmetric");
        check_map(&g, &mesh, &m.cell, |x| [-x[0], x[1]], |t| t + m.quarter);
        let state = numbered(mesh.n_cells());
        let image = m.state(&state);
        let shift = state.p[0] - 3.0 * m.cell.iter().position(|&q| q == 0).unwrap() as f64;
        for (c, &q) in m.cell.iter().enumerate() {
            assert_eq!(image.u[q], [-(c as f64), 2.0 * c as f64]);
            assert_eq!(image.p[q], 3.0 * c as f64 + shift);
        }
        assert_eq!(image.p[0], state.p[0]);
    }

    /// The default mixer is its own point reflection a quarter turn apart (at a quarter turn
    /// minus the time); the image of a state keeps the velocity and reverses the pressure.
    #[test]
    fn the_default_mixer_is_its_own_reversed_point_reflection() {
        let g = MixerGeometry::default();
        let mesh = g.mesh().unwrap();
        let m = ReversedReflection::new(&mesh).expect("symmetric");
        check_map(&g, &mesh, &m.cell, |x| [-x[0], -x[1]], |t| m.quarter - t);
        let state = numbered(mesh.n_cells());
        let image = m.state(&state);
        let shift = state.p[0] + 3.0 * m.cell.iter().position(|&q| q == 0).unwrap() as f64;
        for (c, &q) in m.cell.iter().enumerate() {
            assert_eq!(image.u[q], [c as f64, 2.0 * c as f64]);
            assert_eq!(image.p[q], -3.0 * c as f64 + shift);
        }
        assert_eq!(image.p[0], state.p[0]);
    }
}
