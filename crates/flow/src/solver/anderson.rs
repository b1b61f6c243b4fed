//! Anderson acceleration of a fixed-point iteration `x <- G(x)` (Walker & Ni 2011, "Anderson
//! acceleration for fixed-point iterations", SIAM J. Numer. Anal. 49, 1715).
//!
//! With residuals `f_k = G(x_k) - x_k` and the last `m` differences `dF`, `dG` of `f` and `G`,
//! the next iterate is `x_{k+1} = G(x_k) - dG gamma`, `gamma = argmin |f_k - dF gamma|`.
//! For the power-law Picard map it removes the slow contraction `~ (1 - n)` of plain Picard in
//! pressure-driven regions without destabilising the drag-driven ones.

use std::collections::VecDeque;

use rayon::prelude::*;

/// Anderson mixing state.
#[derive(Debug, Clone)]
pub struct Anderson {
    depth: usize,
    d_f: VecDeque<Vec<f64>>,
    d_g: VecDeque<Vec<f64>>,
    last_f: Vec<f64>,
    last_g: Vec<f64>,
    /// `gram[i][j] = dF_i . dF_j`, kept with the history so that each step computes only the
    /// new difference's products.
    gram: VecDeque<VecDeque<f64>>,
    /// A spare vector for the next residual.
    scratch: Vec<f64>,
    best: f64,
}

/// Entries per parallel chunk of [`dot`]: fixed, so the sum's order and hence its rounding do
/// not depend on the thread count.
const CHUNK: usize = 8192;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(CHUNK)
        .zip(b.par_chunks(CHUNK))
        .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>())
        .collect();
    partial.iter().sum()
}

/// The products `a . b_k` for every `b_k` of `bs`, in one pass: each is summed in the same
/// fixed chunks and order as [`dot`], so it equals `dot(a, b_k)` to the bit.
fn dots(a: &[f64], bs: &[&[f64]]) -> Vec<f64> {
    let m = bs.len();
    let partial: Vec<Vec<f64>> = a
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(q, ac)| {
            let start = q * CHUNK;
            let mut acc = vec![0.0; m];
            for (acc, b) in acc.iter_mut().zip(bs) {
                for (x, y) in ac.iter().zip(&b[start..start + ac.len()]) {
                    *acc += x * y;
                }
            }
            acc
        })
        .collect();
    (0..m).map(|k| partial.iter().map(|p| p[k]).sum()).collect()
}

/// `out = a - b`, reusing `out`'s allocation.
fn difference_into(out: &mut Vec<f64>, a: &[f64], b: &[f64]) {
    out.resize(a.len(), 0.0);
    out.par_chunks_mut(CHUNK)
        .zip(a.par_chunks(CHUNK).zip(b.par_chunks(CHUNK)))
        .for_each(|(o, (a, b))| {
            for ((o, a), b) in o.iter_mut().zip(a).zip(b) {
                *o = a - b;
            }
        });
}

impl Anderson {
    /// Mixing over the last `depth` iterates (0: plain fixed-point iteration).
    pub fn new(depth: usize) -> Self {
        Self {
            depth,
            d_f: VecDeque::new(),
            d_g: VecDeque::new(),
            last_f: Vec::new(),
            last_g: Vec::new(),
            gram: VecDeque::new(),
            scratch: Vec::new(),
            best: f64::INFINITY,
        }
    }

    /// Given the iterate `x` and its image `g = G(x)`, writes the next iterate into `x`.
    pub fn step(&mut self, x: &mut [f64], g: &[f64]) {
        let mut f = std::mem::take(&mut self.scratch);
        difference_into(&mut f, g, x);
        let norm = dot(&f, &f).sqrt();
        // A residual far above the best seen means the history describes another regime.
        if norm > 1e2 * self.best {
            self.d_f.clear();
            self.d_g.clear();
            self.gram.clear();
        }
        self.best = self.best.min(norm);
        if self.depth > 0 && !self.last_f.is_empty() {
            // Reuse the oldest difference vectors once the history is full.
            let (mut df, mut dg) = if self.d_f.len() >= self.depth {
                self.gram.pop_front();
                self.gram.iter_mut().for_each(|row| {
                    row.pop_front();
                });
                (
                    self.d_f.pop_front().unwrap_or_default(),
                    self.d_g.pop_front().unwrap_or_default(),
                )
            } else {
                (Vec::new(), Vec::new())
            };
            difference_into(&mut df, &f, &self.last_f);
            difference_into(&mut dg, g, &self.last_g);
            self.d_f.push_back(df);
            self.d_g.push_back(dg);
            // The new difference's products with the history (itself included).
            let new = self.d_f.back().expect("pushed above");
            let others: Vec<&[f64]> = self.d_f.iter().map(|v| v.as_slice()).collect();
            let row = dots(new, &others);
            for (r, &v) in self.gram.iter_mut().zip(&row) {
                r.push_back(v);
            }
            self.gram.push_back(row.into_iter().collect());
        }
        let m = self.d_f.len();
        x.copy_from_slice(g);
        if m > 0 {
            // Normal equations of the small least-squares problem, with a ridge against
            // collinear columns.
            let mut a = vec![0.0; m * m];
            for i in 0..m {
                for j in 0..=i {
                    // dF_i . dF_j, computed when the later of the two entered the history.
                    let v = self.gram[i][j];
                    a[i * m + j] = v;
                    a[j * m + i] = v;
                }
            }
            let history: Vec<&[f64]> = self.d_f.iter().map(|v| v.as_slice()).collect();
            let mut b = dots(&f, &history);
            let scale = (0..m).map(|i| a[i * m + i]).fold(0.0, f64::max);
            for i in 0..m {
                a[i * m + i] += 1e-10 * scale + f64::MIN_POSITIVE;
            }
            if let Some(gamma) = solve_dense(&mut a, &mut b, m) {
                let d_g = &self.d_g;
                x.par_chunks_mut(CHUNK).enumerate().for_each(|(q, xc)| {
                    let start = q * CHUNK;
                    for (k, gk) in gamma.iter().enumerate() {
                        let dgk = &d_g[k][start..start + xc.len()];
                        for (xi, dgi) in xc.iter_mut().zip(dgk) {
                            *xi -= gk * dgi;
                        }
                    }
                });
            } else {
                self.d_f.clear();
                self.d_g.clear();
                self.gram.clear();
            }
        }
        self.scratch = std::mem::replace(&mut self.last_f, f);
        self.last_g.clear();
        self.last_g.extend_from_slice(g);
    }
}

/// Gaussian elimination with partial pivoting of the `m x m` system `a x = b`.
fn solve_dense(a: &mut [f64], b: &mut [f64], m: usize) -> Option<Vec<f64>> {
    for k in 0..m {
        let piv = (k..m).max_by(|&i, &j| a[i * m + k].abs().total_cmp(&a[j * m + k].abs()))?;
        if a[piv * m + k] == 0.0 || !a[piv * m + k].is_finite() {
            return None;
        }
        if piv != k {
            for j in 0..m {
                a.swap(k * m + j, piv * m + j);
            }
            b.swap(k, piv);
        }
        for i in k + 1..m {
            let f = a[i * m + k] / a[k * m + k];
            for j in k..m {
                a[i * m + j] -= f * a[k * m + j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; m];
    for k in (0..m).rev() {
        let mut s = b[k];
        for j in k + 1..m {
            s -= a[k * m + j] * x[j];
        }
        x[k] = s / a[k * m + k];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar map x -> c + (1 - n) x, Picard's model for a power-law pressure-driven flow in
    /// log variables: plain iteration contracts by 1 - n, Anderson converges in a few steps.
    #[test]
    fn anderson_beats_plain_iteration_on_a_slow_contraction() {
        let map = |x: &[f64]| -> Vec<f64> { x.iter().map(|v| 1.0 + 0.8 * v).collect() };
        let count = |depth: usize| {
            let mut acc = Anderson::new(depth);
            let mut x = vec![0.0, 1.0, -2.0];
            for it in 1..500 {
                let g = map(&x);
                if g.iter().zip(&x).all(|(a, b)| (a - b).abs() < 1e-12) {
                    return it;
                }
                acc.step(&mut x, &g);
            }
            500
        };
        let plain = count(0);
        let accelerated = count(3);
        println!("iterations: plain {plain}, Anderson {accelerated}");
        assert!(plain > 100);
        assert!(accelerated < 10);
    }
}
