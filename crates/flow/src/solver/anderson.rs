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

/// Entries per parallel chunk of the passes: fixed, so every sum's order and hence its rounding
/// do not depend on the thread count.
const CHUNK: usize = 8192;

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
        let n = g.len();
        // Pass 1: f = g - x and |f|^2.
        let mut f = std::mem::take(&mut self.scratch);
        f.resize(n, 0.0);
        let partial: Vec<f64> = f
            .par_chunks_mut(CHUNK)
            .zip(g.par_chunks(CHUNK).zip(x.par_chunks(CHUNK)))
            .map(|(f, (g, x))| {
                for ((f, g), x) in f.iter_mut().zip(g).zip(x) {
                    *f = g - x;
                }
                f.iter().zip(f.iter()).map(|(a, b)| a * b).sum::<f64>()
            })
            .collect();
        let norm = partial.iter().sum::<f64>().sqrt();
        if norm > 1e2 * self.best {
            self.d_f.clear();
            self.d_g.clear();
            self.gram.clear();
        }
        self.best = self.best.min(norm);
        // Pass 2: the new differences, their products with the history (the Gram matrix's new
        // row) and the history's products with f.
        let mut b = Vec::new();
        if self.depth > 0 && !self.last_f.is_empty() {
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
            df.resize(n, 0.0);
            dg.resize(n, 0.0);
            let old: Vec<&[f64]> = self.d_f.iter().map(|v| v.as_slice()).collect();
            let m = old.len() + 1;
            let (last_f, last_g) = (&self.last_f, &self.last_g);
            // Per chunk: [df . dF_k for k in history order, new last; f . dF_k, same order].
            let partial: Vec<Vec<f64>> = df
                .par_chunks_mut(CHUNK)
                .zip(dg.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(q, (dfc, dgc))| {
                    let range = q * CHUNK..q * CHUNK + dfc.len();
                    let fc = &f[range.clone()];
                    for ((d, a), b) in dfc.iter_mut().zip(fc).zip(&last_f[range.clone()]) {
                        *d = a - b;
                    }
                    for ((d, a), b) in dgc
                        .iter_mut()
                        .zip(&g[range.clone()])
                        .zip(&last_g[range.clone()])
                    {
                        *d = a - b;
                    }
                    let mut acc = vec![0.0; 2 * m];
                    for (k, h) in old.iter().chain(std::iter::once(&&*dfc)).enumerate() {
                        let h = &h[if k + 1 < m {
                            range.clone()
                        } else {
                            0..dfc.len()
                        }];
                        for (a, b) in dfc.iter().zip(h) {
                            acc[k] += a * b;
                        }
                        for (a, b) in fc.iter().zip(h) {
                            acc[m + k] += a * b;
                        }
                    }
                    acc
                })
                .collect();
            let sums: Vec<f64> = (0..2 * m)
                .map(|k| partial.iter().map(|p| p[k]).sum())
                .collect();
            let row: VecDeque<f64> = sums[..m].iter().copied().collect();
            for (r, &v) in self.gram.iter_mut().zip(&row) {
                r.push_back(v);
            }
            self.gram.push_back(row);
            self.d_f.push_back(df);
            self.d_g.push_back(dg);
            b = sums[m..].to_vec();
        }
        // Pass 3: x = g - dG gamma, and g kept for the next difference.
        let m = self.d_f.len();
        let mut gamma = Vec::new();
        if m > 0 {
            let mut a = vec![0.0; m * m];
            for i in 0..m {
                for j in 0..=i {
                    let v = self.gram[i][j];
                    a[i * m + j] = v;
                    a[j * m + i] = v;
                }
            }
            let scale = (0..m).map(|i| a[i * m + i]).fold(0.0, f64::max);
            for i in 0..m {
                a[i * m + i] += 1e-10 * scale + f64::MIN_POSITIVE;
            }
            match solve_dense(&mut a, &mut b, m) {
                Some(g) => gamma = g,
                None => {
                    self.d_f.clear();
                    self.d_g.clear();
                    self.gram.clear();
                }
            }
        }
        self.last_g.resize(n, 0.0);
        let d_g = &self.d_g;
        let gamma = &gamma;
        x.par_chunks_mut(CHUNK)
            .zip(self.last_g.par_chunks_mut(CHUNK))
            .zip(g.par_chunks(CHUNK))
            .enumerate()
            .for_each(|(q, ((xc, lc), gc))| {
                let start = q * CHUNK;
                xc.copy_from_slice(gc);
                lc.copy_from_slice(gc);
                for (k, gk) in gamma.iter().enumerate() {
                    let dgk = &d_g[k][start..start + xc.len()];
                    for (xi, dgi) in xc.iter_mut().zip(dgk) {
                        *xi -= gk * dgi;
                    }
                }
            });
        self.scratch = std::mem::replace(&mut self.last_f, f);
    }
}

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

    /// The unfused step (one pass per vector operation), kept as the reference the fused
    /// passes must reproduce bit for bit.
    struct Reference {
        depth: usize,
        d_f: VecDeque<Vec<f64>>,
        d_g: VecDeque<Vec<f64>>,
        last_f: Vec<f64>,
        last_g: Vec<f64>,
        best: f64,
    }

    fn chunked_dots(a: &[f64], bs: &[&[f64]]) -> Vec<f64> {
        let partial: Vec<Vec<f64>> = a
            .chunks(CHUNK)
            .enumerate()
            .map(|(q, ac)| {
                let start = q * CHUNK;
                let mut acc = vec![0.0; bs.len()];
                for (acc, b) in acc.iter_mut().zip(bs) {
                    for (x, y) in ac.iter().zip(&b[start..start + ac.len()]) {
                        *acc += x * y;
                    }
                }
                acc
            })
            .collect();
        (0..bs.len())
            .map(|k| partial.iter().map(|p| p[k]).sum())
            .collect()
    }

    impl Reference {
        fn step(&mut self, x: &mut [f64], g: &[f64]) {
            let f: Vec<f64> = g.iter().zip(x.iter()).map(|(g, x)| g - x).collect();
            let norm = f
                .chunks(CHUNK)
                .map(|c| c.iter().zip(c).map(|(a, b)| a * b).sum::<f64>())
                .collect::<Vec<_>>()
                .iter()
                .sum::<f64>()
                .sqrt();
            if norm > 1e2 * self.best {
                self.d_f.clear();
                self.d_g.clear();
            }
            self.best = self.best.min(norm);
            if self.depth > 0 && !self.last_f.is_empty() {
                if self.d_f.len() >= self.depth {
                    self.d_f.pop_front();
                    self.d_g.pop_front();
                }
                self.d_f
                    .push_back(f.iter().zip(&self.last_f).map(|(a, b)| a - b).collect());
                self.d_g
                    .push_back(g.iter().zip(&self.last_g).map(|(a, b)| a - b).collect());
            }
            let m = self.d_f.len();
            x.copy_from_slice(g);
            if m > 0 {
                let history: Vec<&[f64]> = self.d_f.iter().map(|v| v.as_slice()).collect();
                let mut a = vec![0.0; m * m];
                for i in 0..m {
                    let row = chunked_dots(history[i], &history[..=i]);
                    for (j, v) in row.into_iter().enumerate() {
                        a[i * m + j] = v;
                        a[j * m + i] = v;
                    }
                }
                let mut b = chunked_dots(&f, &history);
                let scale = (0..m).map(|i| a[i * m + i]).fold(0.0, f64::max);
                for i in 0..m {
                    a[i * m + i] += 1e-10 * scale + f64::MIN_POSITIVE;
                }
                match solve_dense(&mut a, &mut b, m) {
                    Some(gamma) => {
                        for (k, gk) in gamma.iter().enumerate() {
                            for (xi, dgi) in x.iter_mut().zip(&self.d_g[k]) {
                                *xi -= gk * dgi;
                            }
                        }
                    }
                    None => {
                        self.d_f.clear();
                        self.d_g.clear();
                    }
                }
            }
            self.last_f = f;
            self.last_g = g.to_vec();
        }
    }

    /// The fused passes give the reference's bits: a nonlinear map on a vector of several
    /// chunks, through a history that fills, slides and is reset by a jump of the residual.
    #[test]
    fn fused_passes_match_the_unfused_step() {
        let n = 3 * CHUNK + 17;
        let map = |x: &[f64], k: usize| -> Vec<f64> {
            let jump = if k == 9 { 1e4 } else { 1.0 };
            x.iter()
                .enumerate()
                .map(|(i, v)| jump * (0.3 * (i as f64 * 0.01).sin()) + 0.7 * v - 0.05 * v * v.abs())
                .collect()
        };
        for depth in [0, 1, 3, 5] {
            let mut fused = Anderson::new(depth);
            let mut reference = Reference {
                depth,
                d_f: VecDeque::new(),
                d_g: VecDeque::new(),
                last_f: Vec::new(),
                last_g: Vec::new(),
                best: f64::INFINITY,
            };
            let mut x: Vec<f64> = (0..n).map(|i| (i % 7) as f64 * 0.1).collect();
            let mut y = x.clone();
            for k in 0..16 {
                let g = map(&x, k);
                fused.step(&mut x, &g);
                reference.step(&mut y, &g);
                assert!(
                    x.iter().zip(&y).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "depth {depth}, step {k}"
                );
            }
        }
    }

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
