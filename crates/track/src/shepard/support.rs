//! Which nodes' weight disks contain a point: `W_k(p) > 0` iff `|p - x_k| < R_w,k`.
//!
//! QSHEP2D searches every node within the largest radius `RMAX` and tests each. On a mesh whose
//! cells shrink by orders of magnitude (the tip gaps of a mixer), a small-radius region would then
//! scan thousands of candidates. Instead the disks themselves are put in a bounding-box tree: the
//! nodes are split at the median of their centres along the wider axis until at most [`LEAF`]
//! remain, and every tree node keeps the bounding box of its disks (each widened by a relative
//! `1e-6` of its radius, so rounding can never prune a disk the exact test would accept). A query
//! descends only into boxes that contain the point and tests each disk of the leaves it reaches,
//! so its work follows the number of disks that contain it whatever the grading, and it needs no
//! memory beyond a fixed stack and the caller's output list (no allocation per query).
//!
//! A node's disk neighbours have similar radii on any smoothly graded mesh, so the leaf boxes stay
//! tight; the set found is exactly the brute-force one (the tests check it).

use super::neighbours::dist2;

/// At most this many disks per leaf.
const LEAF: usize = 16;

/// Relative widening of each disk's box against rounding in the box test.
const BOX_MARGIN: f64 = 1e-6;

/// Deepest stack a query can need: the tree depth is `log2(N / LEAF) + 1 < 32` for u32 indices.
const MAX_DEPTH: usize = 64;

/// One node of the tree: the box of its disks and either its leaf range or its children.
#[derive(Debug, Clone, Copy)]
struct BoxNode {
    lo: [f64; 2],
    hi: [f64; 2],
    /// Leaf: `disks[start..end]`. Inner: `start == u32::MAX`, the left child follows this node and
    /// `end` is the right child.
    start: u32,
    end: u32,
}

/// The tree of weight disks, for "which disks contain p".
#[derive(Debug, Clone)]
pub(crate) struct Support {
    nodes: Vec<BoxNode>,
    /// Disks in leaf order: centre x, centre y, squared radius.
    disks: Vec<[f64; 3]>,
    /// Stored node index of each disk, in leaf order.
    ids: Vec<u32>,
    /// Classes of radii a factor 2 wide (a statistic of the grading).
    classes: usize,
}

impl Support {
    /// The tree of the disks around `points` with squared radii `radius_sq`.
    pub(crate) fn new(points: &[[f64; 2]], radius_sq: &[f64]) -> Self {
        let mut ids: Vec<u32> = (0..points.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * points.len() / LEAF + 2);
        build(points, radius_sq, &mut ids, 0, &mut nodes);
        let disks = ids
            .iter()
            .map(|&k| {
                let p = points[k as usize];
                [p[0], p[1], radius_sq[k as usize]]
            })
            .collect();
        Self {
            nodes,
            disks,
            ids,
            classes: class_count(radius_sq),
        }
    }

    /// Appends to `out` (after clearing it) every `(node, |p - x_node|^2)` with
    /// `|p - x_node| < R_w,node`, sorted by node index (a summation order fixed by the data, not
    /// by the search structure). `points` and `radius_sq` are those the tree was built from.
    pub(crate) fn containing(
        &self,
        points: &[[f64; 2]],
        radius_sq: &[f64],
        p: [f64; 2],
        out: &mut Vec<(u32, f64)>,
    ) {
        out.clear();
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; MAX_DEPTH];
        let mut depth = 1;
        while depth > 0 {
            depth -= 1;
            let index = stack[depth];
            let node = self.nodes[index as usize];
            if !(p[0] >= node.lo[0]
                && p[0] <= node.hi[0]
                && p[1] >= node.lo[1]
                && p[1] <= node.hi[1])
            {
                continue;
            }
            if node.start != u32::MAX {
                let range = node.start as usize..node.end as usize;
                for (disk, &k) in self.disks[range.clone()].iter().zip(&self.ids[range]) {
                    let d2 = dist2(p, [disk[0], disk[1]]);
                    if d2 < disk[2] {
                        debug_assert_eq!(d2, dist2(p, points[k as usize]));
                        debug_assert_eq!(disk[2], radius_sq[k as usize]);
                        out.push((k, d2));
                    }
                }
            } else {
                // Right child below, left on top: the left subtree is searched first.
                stack[depth] = node.end;
                stack[depth + 1] = index + 1;
                depth += 2;
            }
        }
        out.sort_unstable_by_key(|&(k, _)| k);
    }

    /// Number of classes of weight radii, each a factor 2 wide.
    pub(crate) fn class_count(&self) -> usize {
        self.classes
    }
}

/// Builds the subtree of the disks `ids` (reordered into leaf order), appending its nodes in
/// preorder; `offset` is the position of `ids[0]` in the whole list.
fn build(
    points: &[[f64; 2]],
    radius_sq: &[f64],
    ids: &mut [u32],
    offset: usize,
    nodes: &mut Vec<BoxNode>,
) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let (mut clo, mut chi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &k in ids.iter() {
        let p = points[k as usize];
        let r = radius_sq[k as usize].sqrt() * (1.0 + BOX_MARGIN);
        for a in 0..2 {
            lo[a] = lo[a].min(p[a] - r);
            hi[a] = hi[a].max(p[a] + r);
            clo[a] = clo[a].min(p[a]);
            chi[a] = chi[a].max(p[a]);
        }
    }
    let here = nodes.len();
    nodes.push(BoxNode {
        lo,
        hi,
        start: offset as u32,
        end: (offset + ids.len()) as u32,
    });
    if ids.len() <= LEAF {
        return;
    }
    let axis = usize::from(chi[1] - clo[1] > chi[0] - clo[0]);
    let mid = ids.len() / 2;
    ids.select_nth_unstable_by(mid, |&a, &b| {
        points[a as usize][axis]
            .total_cmp(&points[b as usize][axis])
            .then(a.cmp(&b))
    });
    let (left, right) = ids.split_at_mut(mid);
    build(points, radius_sq, left, offset, nodes);
    let right_index = nodes.len();
    build(points, radius_sq, right, offset + mid, nodes);
    nodes[here].start = u32::MAX;
    nodes[here].end = right_index as u32;
}

/// Number of distinct classes `floor(log2(R_w,k / R_min))` among the radii.
fn class_count(radius_sq: &[f64]) -> usize {
    let min_sq = radius_sq.iter().copied().fold(f64::INFINITY, f64::min);
    let mut seen = [false; 64];
    for &r2 in radius_sq {
        // log2 of the radius ratio = 0.5 log2 of the squared ratio, capped at 63.
        let c = ((0.5 * (r2 / min_sq).log2()).floor().max(0.0) as usize).min(63);
        seen[c] = true;
    }
    seen.iter().filter(|&&s| s).count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn finds_exactly_the_disks_a_brute_force_scan_finds() {
        // Radii spread over three decades, as on a graded mesh.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let n = 2000;
        let points: Vec<[f64; 2]> = (0..n).map(|_| [rng.random(), rng.random()]).collect();
        let radius_sq: Vec<f64> = points
            .iter()
            .map(|p| (0.001 * 1000f64.powf(p[0])).powi(2))
            .collect();
        let support = Support::new(&points, &radius_sq);
        assert!(support.class_count() >= 9, "{}", support.class_count());
        let mut out = Vec::new();
        for _ in 0..300 {
            let p = [rng.random_range(-0.1..1.1), rng.random_range(-0.1..1.1)];
            support.containing(&points, &radius_sq, p, &mut out);
            let brute: Vec<(u32, f64)> = (0..n)
                .filter_map(|k| {
                    let d2 = dist2(p, points[k]);
                    (d2 < radius_sq[k]).then_some((k as u32, d2))
                })
                .collect();
            assert_eq!(out, brute);
        }
    }

    #[test]
    fn exact_ties_on_a_grid_are_decided_as_by_a_brute_force_scan() {
        // Nodes and radii exact in binary: query points on disk rims and box edges.
        let n = 24;
        let points: Vec<[f64; 2]> = (0..n * n)
            .map(|i| [(i % n) as f64 * 0.125, (i / n) as f64 * 0.125])
            .collect();
        let radius_sq: Vec<f64> = (0..n * n).map(|i| [0.0625, 0.25][i % 3 / 2]).collect();
        let support = Support::new(&points, &radius_sq);
        let mut out = Vec::new();
        for i in 0..(2 * n + 3) * (2 * n + 3) {
            let m = 2 * n + 3;
            let p = [
                (i % m) as f64 * 0.0625 - 0.125,
                (i / m) as f64 * 0.0625 - 0.125,
            ];
            support.containing(&points, &radius_sq, p, &mut out);
            let brute: Vec<(u32, f64)> = (0..n * n)
                .filter_map(|k| {
                    let d2 = dist2(p, points[k]);
                    (d2 < radius_sq[k]).then_some((k as u32, d2))
                })
                .collect();
            assert_eq!(out, brute, "at {p:?}");
        }
    }
}
