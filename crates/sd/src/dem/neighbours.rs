//! Candidate pairs within a centre distance: a hashed cell list, rebuilt every step in `O(N)`.
//! Hashing (rather than a box of cells) keeps the cost independent of how far the fragments
//! have drifted apart after a breakup.

use std::collections::HashMap;

/// Cells of side `reach` keyed by their integer coordinates; reused across steps.
pub(crate) struct CellList {
    reach: f64,
    cells: HashMap<[i64; 3], Vec<u32>>,
}

impl CellList {
    /// A cell list for pairs closer than `reach` (units of the positions).
    pub fn new(reach: f64) -> Self {
        Self {
            reach,
            cells: HashMap::new(),
        }
    }

    fn key(&self, p: &[f64; 3]) -> [i64; 3] {
        p.map(|c| (c / self.reach).floor() as i64)
    }

    /// Calls `f(i, j)` once for every pair `i < j` with centre distance below `reach`.
    pub fn for_each_pair(&mut self, x: &[[f64; 3]], mut f: impl FnMut(usize, usize)) {
        for list in self.cells.values_mut() {
            list.clear();
        }
        for (i, p) in x.iter().enumerate() {
            let k = self.key(p);
            self.cells.entry(k).or_default().push(i as u32);
        }
        self.cells.retain(|_, v| !v.is_empty());
        let r2 = self.reach * self.reach;
        for (i, p) in x.iter().enumerate() {
            let k = self.key(p);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        let Some(list) = self.cells.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else {
                            continue;
                        };
                        for &j in list {
                            let j = j as usize;
                            if j <= i {
                                continue;
                            }
                            let q = &x[j];
                            let d2 = (q[0] - p[0]).powi(2)
                                + (q[1] - p[1]).powi(2)
                                + (q[2] - p[2]).powi(2);
                            if d2 < r2 {
                                f(i, j);
                            }
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_close_pairs() {
        // A scattered set, including far-apart groups.
        let x: Vec<[f64; 3]> = (0..120)
            .map(|k| {
                let t = k as f64;
                let far = if k % 3 == 0 { 500.0 } else { 0.0 };
                [far + 7.0 * (1.3 * t).sin(), 6.0 * (0.7 * t).cos(), 0.05 * t]
            })
            .collect();
        let reach = 3.0;
        let mut found = Vec::new();
        CellList::new(reach).for_each_pair(&x, |i, j| found.push((i, j)));
        found.sort_unstable();
        let mut brute = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let d2: f64 = (0..3).map(|c| (x[i][c] - x[j][c]).powi(2)).sum();
                if d2 < reach * reach {
                    brute.push((i, j));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(found, brute);
    }
}
