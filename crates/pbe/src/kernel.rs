//! Fragment distributions `beta(p, q)`: how many fragments of size `p` a breaking parent of size
//! `q` produces.
//!
//! A kernel is *compiled* once for a number of classes `P` into a [`BreakupOperator`], which
//! evaluates the right-hand side of eqs. 12-13 in O(number of nonzero `beta`) work: O(P) for the
//! ternary kernel (each parent feeds at most four classes; its coefficients written out, one pass
//! over groups of four parents, `kernel/ternary.rs`) and, through a running suffix sum, O(P) for
//! the binary uniform kernel too.

use crate::error::PbeError;
use crate::ode::{LinearSolver, RhsResult};

mod ternary;

/// Relative tolerance on the mass balance of each column of a user table.
const TABLE_MASS_TOLERANCE: f64 = 1e-10;

/// A fragment distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum Kernel {
    /// The paper's ternary kernel (Frungieri et al. 2022, section 3.3, with the `4m+3` row corrected
    /// as in `physics.md` section 6): a parent of `q` gives one fragment of about `q/2` and two of
    /// about `q/4`. Classes `p < 4` cannot break.
    ///
    /// | parent | daughters (beta) |
    /// |---|---|
    /// | 4m   | 2m: 1.0; m: 2.0 |
    /// | 4m+1 | 2m: 0.5; 2m+1: 0.5; m: 1.5; m+1: 0.5 |
    /// | 4m+2 | 2m+1: 0.5; 2m+2: 0.5; m: 1.5; m+1: 0.5 |
    /// | 4m+3 | 2m+1: 0.5; 2m+2: 0.5; m: 0.5; m+1: 1.5 |
    Ternary,
    /// Binary breakage with a uniform daughter distribution: `beta(p, q) = 2 / (q - 1)` for
    /// `p < q`. Every class `q >= 2` can break.
    BinaryUniform,
    /// Any user table `beta(p, q)`; see [`KernelTable`].
    Table(KernelTable),
}

/// A user fragment distribution, `beta[(p - 1) * P + (q - 1)] = beta(p, q)`.
///
/// Rules checked by [`KernelTable::new`]: entries finite and `>= 0`; `beta(p, q) = 0` for `p >= q`
/// (fragments are smaller than their parent); every column with a nonzero entry conserves mass,
/// `sum_p p beta(p, q) = q` to a relative 1e-10. A column of zeros marks a class that cannot break.
#[derive(Clone, Debug, PartialEq)]
pub struct KernelTable {
    classes: usize,
    beta: Vec<f64>,
}

impl KernelTable {
    /// Checks and wraps a row-major `P x P` table.
    pub fn new(classes: usize, beta: Vec<f64>) -> Result<Self, PbeError> {
        if beta.len() != classes * classes {
            return Err(PbeError::invalid(
                "kernel",
                format!(
                    "a table for {classes} classes must have {classes} x {classes} entries, got {}",
                    beta.len()
                ),
            ));
        }
        for p in 1..=classes {
            for q in 1..=classes {
                let b = beta[(p - 1) * classes + (q - 1)];
                if !b.is_finite() || b < 0.0 {
                    return Err(PbeError::invalid(
                        format!("kernel[{}, {}]", p - 1, q - 1),
                        format!("beta(p={p}, q={q}) must be finite and >= 0, got {b}"),
                    ));
                }
                if p >= q && b != 0.0 {
                    return Err(PbeError::invalid(
                        format!("kernel[{}, {}]", p - 1, q - 1),
                        format!(
                            "beta(p={p}, q={q}) = {b}, but a fragment must be smaller than its \
                             parent (beta(p, q) = 0 for p >= q)"
                        ),
                    ));
                }
            }
        }
        for q in 1..=classes {
            let mass: f64 = (1..q)
                .map(|p| p as f64 * beta[(p - 1) * classes + (q - 1)])
                .sum();
            if mass != 0.0 && ((mass - q as f64) / q as f64).abs() > TABLE_MASS_TOLERANCE {
                return Err(PbeError::invalid(
                    format!("kernel[:, {}]", q - 1),
                    format!(
                        "column q={q} does not conserve mass: sum_p p beta(p, q) = {mass}, \
                         expected {q} (or all zeros for a class that cannot break)"
                    ),
                ));
            }
        }
        Ok(Self { classes, beta })
    }

    /// Number of classes `P`.
    pub fn classes(&self) -> usize {
        self.classes
    }

    /// `beta(p, q)`, 1-based.
    pub fn get(&self, p: usize, q: usize) -> f64 {
        self.beta[(p - 1) * self.classes + (q - 1)]
    }
}

impl Kernel {
    /// Parses the kernel names used in case files and the Python API.
    pub fn from_name(name: &str) -> Result<Self, PbeError> {
        match name {
            "ternary" => Ok(Kernel::Ternary),
            "binary-uniform" => Ok(Kernel::BinaryUniform),
            other => Err(PbeError::invalid(
                "kernel",
                format!(
                    "unknown kernel {other:?}; expected \"ternary\", \"binary-uniform\" or a table"
                ),
            )),
        }
    }

    /// The name used in files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Kernel::Ternary => "ternary",
            Kernel::BinaryUniform => "binary-uniform",
            Kernel::Table(_) => "table",
        }
    }

    /// Daughters of a parent of size `q` under the ternary kernel, as `(size, beta)` pairs (sizes
    /// may repeat; their contributions add). Empty for `q < 4`.
    pub fn ternary_daughters(q: usize) -> Vec<(usize, f64)> {
        if q < 4 {
            return Vec::new();
        }
        let m = q / 4;
        match q % 4 {
            0 => vec![(2 * m, 1.0), (m, 2.0)],
            1 => vec![(2 * m, 0.5), (2 * m + 1, 0.5), (m, 1.5), (m + 1, 0.5)],
            2 => vec![(2 * m + 1, 0.5), (2 * m + 2, 0.5), (m, 1.5), (m + 1, 0.5)],
            _ => vec![(2 * m + 1, 0.5), (2 * m + 2, 0.5), (m, 0.5), (m + 1, 1.5)],
        }
    }

    /// Whether a parent of size `q` can break under this kernel.
    pub fn can_break(&self, q: usize) -> bool {
        match self {
            Kernel::Ternary => q >= 4,
            Kernel::BinaryUniform => q >= 2,
            Kernel::Table(t) => q <= t.classes && (1..q).any(|p| t.get(p, q) != 0.0),
        }
    }

    /// Compiles the kernel for `classes` size classes.
    pub fn compile(&self, classes: usize) -> Result<BreakupOperator, PbeError> {
        if classes < 1 {
            return Err(PbeError::invalid(
                "P",
                format!("the number of classes must be >= 1, got {classes}"),
            ));
        }
        let births = match self {
            Kernel::BinaryUniform => Births::BinaryUniform,
            Kernel::Ternary => Births::Ternary,
            Kernel::Table(t) => {
                if t.classes != classes {
                    return Err(PbeError::invalid(
                        "kernel",
                        format!(
                            "the table has {} classes but the population has {classes}",
                            t.classes
                        ),
                    ));
                }
                Births::sparse(classes, |q| {
                    (1..q)
                        .filter(|&p| t.get(p, q) != 0.0)
                        .map(|p| (p, t.get(p, q)))
                        .collect()
                })
            }
        };
        let breakable = (1..=classes).map(|q| self.can_break(q)).collect();
        Ok(BreakupOperator {
            classes,
            births,
            breakable,
        })
    }
}

/// Where the fragments of each parent go.
#[derive(Clone, Debug)]
enum Births {
    /// Compressed columns: daughters of parent `q` (0-based) are
    /// `daughter[start[q]..start[q + 1]]` with coefficients `coef[..]`.
    Sparse {
        start: Vec<usize>,
        daughter: Vec<u32>,
        coef: Vec<f64>,
    },
    /// `beta(p, q) = 2/(q-1)`: births by a running suffix sum.
    BinaryUniform,
    /// The ternary kernel, its coefficients written out (`ternary`).
    Ternary,
}

impl Births {
    fn sparse(classes: usize, daughters: impl Fn(usize) -> Vec<(usize, f64)>) -> Self {
        let mut start = Vec::with_capacity(classes + 1);
        let mut daughter = Vec::new();
        let mut coef = Vec::new();
        start.push(0);
        for q in 1..=classes {
            for (p, b) in daughters(q) {
                daughter.push((p - 1) as u32);
                coef.push(b);
            }
            start.push(daughter.len());
        }
        Births::Sparse {
            start,
            daughter,
            coef,
        }
    }
}

/// The fragmentation operator of eqs. 12-13 for a fixed number of classes: `dn/dt = A(f) n`.
#[derive(Clone, Debug)]
pub struct BreakupOperator {
    classes: usize,
    births: Births,
    breakable: Vec<bool>,
}

impl BreakupOperator {
    /// Number of classes `P`.
    pub fn classes(&self) -> usize {
        self.classes
    }

    /// Whether class `q` (1-based) can break.
    pub fn can_break(&self, q: usize) -> bool {
        self.breakable[q - 1]
    }

    /// The nonzero entries of `beta` as `(p, q, beta(p, q))`, 1-based, parents in increasing
    /// order (entries naming the same pair are not merged).
    pub fn entries(&self) -> Vec<(usize, usize, f64)> {
        match &self.births {
            Births::Sparse {
                start,
                daughter,
                coef,
            } => (0..self.classes)
                .flat_map(|q| {
                    (start[q]..start[q + 1])
                        .map(move |k| (daughter[k] as usize + 1, q + 1, coef[k]))
                })
                .collect(),
            Births::BinaryUniform => (2..=self.classes)
                .flat_map(|q| (1..q).map(move |p| (p, q, 2.0 / (q - 1) as f64)))
                .collect(),
            Births::Ternary => (1..=self.classes)
                .flat_map(|q| {
                    Kernel::ternary_daughters(q)
                        .into_iter()
                        .map(move |(p, b)| (p, q, b))
                })
                .collect(),
        }
    }

    /// Evaluates eq. 12-13: `dndt_p = -r_p + sum_{q>p} beta(p, q) r_q` with the death rates
    /// `r_q = rates_q n_q`. All slices have length `P`; `dndt` is overwritten.
    ///
    /// The rates of classes that cannot break must be zero (checked where rates are built).
    #[inline]
    pub fn apply(&self, rates: &[f64], n: &[f64], dndt: &mut [f64]) {
        let p_max = self.classes;
        debug_assert!(rates.len() == p_max && n.len() == p_max && dndt.len() == p_max);
        let losses = |dndt: &mut [f64]| {
            for i in 0..p_max {
                dndt[i] = -rates[i] * n[i];
            }
        };
        match &self.births {
            Births::Ternary => ternary::apply(rates, n, &mut dndt[..p_max]),
            Births::Sparse {
                start,
                daughter,
                coef,
            } => {
                losses(dndt);
                for q in 0..p_max {
                    let r = rates[q] * n[q];
                    if r == 0.0 {
                        continue;
                    }
                    for k in start[q]..start[q + 1] {
                        dndt[daughter[k] as usize] += coef[k] * r;
                    }
                }
            }
            Births::BinaryUniform => {
                losses(dndt);
                // births_p = sum_{q > p} 2 r_q / (q - 1), accumulated from the largest class down.
                let mut suffix = 0.0;
                for i in (0..p_max).rev() {
                    dndt[i] += suffix;
                    let q = i + 1;
                    if q >= 2 {
                        suffix += 2.0 * rates[i] * n[i] / (q - 1) as f64;
                    }
                }
            }
        }
    }

    /// Solves `(I - gamma A) x = b` in place (`b` becomes `x`), with `A` the operator of
    /// [`Self::apply`] and `inv_diag[p] = 1 / (1 + gamma rates[p])` (see
    /// [`Self::shifted_inverse_diagonal`]), in O(nonzeros) work.
    ///
    /// `A` is upper triangular (fragments are smaller than their parent), so back substitution
    /// from the largest class down,
    ///
    /// ```text
    /// x_p = (b_p + gamma sum_{q > p} beta(p, q) rates_q x_q) / (1 + gamma rates_p),
    /// ```
    ///
    /// is exact: each `x_q` is final when reached and is then scattered to its daughters. With
    /// `gamma >= 0` and non-negative rates no division by zero or cancellation in the diagonal
    /// can occur.
    pub fn solve_shifted(&self, rates: &[f64], gamma: f64, inv_diag: &[f64], b: &mut [f64]) {
        let p_max = self.classes;
        debug_assert!(rates.len() == p_max && inv_diag.len() == p_max && b.len() == p_max);
        match &self.births {
            Births::Ternary => ternary::solve_shifted(rates, gamma, inv_diag, &mut b[..p_max]),
            Births::Sparse {
                start,
                daughter,
                coef,
            } => {
                for q in (0..p_max).rev() {
                    let x = b[q] * inv_diag[q];
                    b[q] = x;
                    let r = gamma * rates[q] * x;
                    if r == 0.0 {
                        continue;
                    }
                    for k in start[q]..start[q + 1] {
                        b[daughter[k] as usize] += coef[k] * r;
                    }
                }
            }
            Births::BinaryUniform => {
                let mut suffix = 0.0;
                for i in (0..p_max).rev() {
                    let x = (b[i] + gamma * suffix) * inv_diag[i];
                    b[i] = x;
                    let q = i + 1;
                    if q >= 2 {
                        suffix += 2.0 * rates[i] * x / (q - 1) as f64;
                    }
                }
            }
        }
    }

    /// `inv_diag[p] = 1 / (1 + gamma rates[p])`, the diagonal of [`Self::solve_shifted`].
    pub fn shifted_inverse_diagonal(rates: &[f64], gamma: f64, inv_diag: &mut [f64]) {
        for (d, &r) in inv_diag.iter_mut().zip(rates) {
            *d = 1.0 / (1.0 + gamma * r);
        }
    }
}

/// The linear solves of the chord iteration ([`crate::ode::newton`]) for `dn/dt = A n`: `J = A`
/// exactly (the problem is linear), `I - gamma A` triangular ([`BreakupOperator::solve_shifted`],
/// O(nonzeros) per solve, P divisions per setup), its spectral radius `max_p f_p`.
pub struct BreakupSolver<'a> {
    op: &'a BreakupOperator,
    rates: &'a [f64],
    gamma: f64,
    inv_diag: Vec<f64>,
    rho: f64,
}

impl<'a> BreakupSolver<'a> {
    /// A solver for `op` with the breakup frequencies `rates` (1/s, index `p - 1`).
    pub fn new(op: &'a BreakupOperator, rates: &'a [f64]) -> Self {
        BreakupSolver {
            op,
            rates,
            gamma: f64::NAN,
            inv_diag: vec![0.0; rates.len()],
            rho: rates.iter().cloned().fold(0.0, f64::max),
        }
    }
}

impl LinearSolver for BreakupSolver<'_> {
    fn setup(&mut self, _t: f64, _y: &[f64], gamma: f64) -> RhsResult {
        if gamma != self.gamma {
            BreakupOperator::shifted_inverse_diagonal(self.rates, gamma, &mut self.inv_diag);
            self.gamma = gamma;
        }
        Ok(())
    }

    fn solve(&mut self, b: &mut [f64]) -> RhsResult {
        self.op
            .solve_shifted(self.rates, self.gamma, &self.inv_diag, b);
        Ok(())
    }

    /// The eigenvalues of the triangular `A` are `-f_p`.
    fn spectral_radius(&self) -> Option<f64> {
        Some(self.rho)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each ternary row gives exactly three fragments and conserves mass, for every parent size.
    #[test]
    fn ternary_rows_conserve_mass_and_count() {
        for q in 4..=5000 {
            let d = Kernel::ternary_daughters(q);
            let count: f64 = d.iter().map(|&(_, b)| b).sum();
            let mass: f64 = d.iter().map(|&(p, b)| p as f64 * b).sum();
            assert_eq!(count, 3.0, "parent {q}: fragment count {count}");
            assert_eq!(mass, q as f64, "parent {q}: fragment mass {mass}");
            assert!(d.iter().all(|&(p, _)| p >= 1 && p < q), "parent {q}: {d:?}");
        }
        assert!(Kernel::ternary_daughters(3).is_empty());
    }

    /// The compiled operator conserves mass (sum p dn_p = 0) and changes the count by exactly
    /// 2 r_q per ternary breakup (three fragments replace one parent).
    #[test]
    fn operator_conserves_mass_per_parent() {
        let classes = 137;
        for kernel in [Kernel::Ternary, Kernel::BinaryUniform] {
            let op = kernel.compile(classes).unwrap();
            for q in 1..=classes {
                let mut n = vec![0.0; classes];
                n[q - 1] = 1.0;
                let rates: Vec<f64> = (1..=classes)
                    .map(|p| {
                        if op.can_break(p) {
                            0.37 * p as f64
                        } else {
                            0.0
                        }
                    })
                    .collect();
                let mut dndt = vec![0.0; classes];
                op.apply(&rates, &n, &mut dndt);
                let dmass: f64 = dndt
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (i + 1) as f64 * d)
                    .sum();
                assert!(
                    dmass.abs() <= 1e-12 * q as f64,
                    "{kernel:?} q={q}: dmass {dmass}"
                );
                let dcount: f64 = dndt.iter().sum();
                let gained = match (&kernel, op.can_break(q)) {
                    (_, false) => 0.0,
                    (Kernel::Ternary, true) => 2.0,
                    _ => 1.0,
                };
                let expected = gained * rates[q - 1];
                assert!(
                    (dcount - expected).abs() <= 1e-12 * (1.0 + expected),
                    "{kernel:?} q={q}: dcount {dcount}, expected {expected}"
                );
                // Classes below the breakable threshold are only born, never lost.
                if !op.can_break(q) {
                    assert!(dndt.iter().all(|&d| d == 0.0));
                }
            }
        }
    }

    /// A table equal to the ternary kernel gives the same operator as the built-in one.
    #[test]
    fn table_reproduces_ternary() {
        let classes = 64;
        let mut beta = vec![0.0; classes * classes];
        for q in 4..=classes {
            for (p, b) in Kernel::ternary_daughters(q) {
                beta[(p - 1) * classes + (q - 1)] += b;
            }
        }
        let table = Kernel::Table(KernelTable::new(classes, beta).unwrap());
        let a = table.compile(classes).unwrap();
        let b = Kernel::Ternary.compile(classes).unwrap();
        let rates: Vec<f64> = (1..=classes)
            .map(|p| if p >= 4 { p as f64 } else { 0.0 })
            .collect();
        let n: Vec<f64> = (1..=classes).map(|p| 1.0 / p as f64).collect();
        let (mut da, mut db) = (vec![0.0; classes], vec![0.0; classes]);
        a.apply(&rates, &n, &mut da);
        b.apply(&rates, &n, &mut db);
        for (x, y) in da.iter().zip(&db) {
            assert!((x - y).abs() <= 1e-14 * x.abs().max(1.0));
        }
        for q in 1..=classes {
            assert_eq!(a.can_break(q), q >= 4);
        }
    }

    /// The written-out ternary passes (`kernel/ternary.rs`) against the compressed columns built
    /// from `ternary_daughters`, for every P up to 70 (all partial last groups and the small
    /// cases where group 1 feeds itself) and two larger ones: the right-hand side and the
    /// shifted solve agree to rounding.
    #[test]
    fn specialised_ternary_matches_the_compressed_columns() {
        for classes in (1..=70).chain([403, 1001]) {
            let fast = Kernel::Ternary.compile(classes).unwrap();
            let generic = BreakupOperator {
                classes,
                births: Births::sparse(classes, Kernel::ternary_daughters),
                breakable: (1..=classes).map(|q| q >= 4).collect(),
            };
            let rates: Vec<f64> = (1..=classes)
                .map(|p| if p >= 4 { 0.3 + (p as f64).sqrt() } else { 0.0 })
                .collect();
            let n: Vec<f64> = (1..=classes)
                .map(|p| 1.0 + (p as f64 * 0.37).sin())
                .collect();
            let (mut a, mut b) = (vec![f64::NAN; classes], vec![f64::NAN; classes]);
            fast.apply(&rates, &n, &mut a);
            generic.apply(&rates, &n, &mut b);
            let scale = rates.iter().zip(&n).map(|(r, n)| r * n).fold(1.0, f64::max);
            for p in 0..classes {
                assert!(
                    (a[p] - b[p]).abs() <= 1e-14 * scale,
                    "P={classes} apply p={}: {} vs {}",
                    p + 1,
                    a[p],
                    b[p]
                );
            }
            for gamma in [0.0, 0.05, 2.0, 1e3] {
                let mut inv_diag = vec![0.0; classes];
                BreakupOperator::shifted_inverse_diagonal(&rates, gamma, &mut inv_diag);
                let (mut x, mut y) = (n.clone(), n.clone());
                fast.solve_shifted(&rates, gamma, &inv_diag, &mut x);
                generic.solve_shifted(&rates, gamma, &inv_diag, &mut y);
                let scale = y.iter().fold(1.0, |s: f64, v| s.max(v.abs()));
                for p in 0..classes {
                    assert!(
                        (x[p] - y[p]).abs() <= 1e-13 * scale,
                        "P={classes} gamma={gamma} solve p={}: {} vs {}",
                        p + 1,
                        x[p],
                        y[p]
                    );
                }
            }
            assert_eq!(fast.entries(), generic.entries(), "P={classes}");
        }
    }

    /// The binary uniform suffix sum equals the dense sum.
    #[test]
    fn binary_uniform_matches_dense_sum() {
        let classes = 50;
        let op = Kernel::BinaryUniform.compile(classes).unwrap();
        let rates: Vec<f64> = (1..=classes)
            .map(|p| if p >= 2 { (p as f64).sqrt() } else { 0.0 })
            .collect();
        let n: Vec<f64> = (1..=classes)
            .map(|p| (p as f64 * 0.3).sin().abs())
            .collect();
        let mut d = vec![0.0; classes];
        op.apply(&rates, &n, &mut d);
        for p in 1..=classes {
            let births: f64 = (p + 1..=classes)
                .map(|q| 2.0 / (q - 1) as f64 * rates[q - 1] * n[q - 1])
                .sum();
            let dense = -rates[p - 1] * n[p - 1] + births;
            assert!(
                (d[p - 1] - dense).abs() <= 1e-13 * dense.abs().max(1.0),
                "p={p}"
            );
        }
    }

    /// `solve_shifted` inverts `I - gamma A`: applying `I - gamma A` to its result gives back `b`,
    /// for each kernel and a user table.
    #[test]
    fn shifted_solve_inverts_the_operator() {
        let classes = 97;
        let mut beta = vec![0.0; classes * classes];
        for q in 2..=classes {
            // Binary into p and q - p with weights from a hat: a table with a dense column.
            let w: Vec<f64> = (1..q).map(|p| 1.0 + (p * (q - p)) as f64).collect();
            let mass: f64 = (1..q).map(|p| p as f64 * w[p - 1]).sum();
            for p in 1..q {
                beta[(p - 1) * classes + (q - 1)] = w[p - 1] * q as f64 / mass;
            }
        }
        let table = Kernel::Table(KernelTable::new(classes, beta).unwrap());
        for kernel in [Kernel::Ternary, Kernel::BinaryUniform, table] {
            let op = kernel.compile(classes).unwrap();
            let rates: Vec<f64> = (1..=classes)
                .map(|p| {
                    if op.can_break(p) {
                        0.1 * (p as f64).powf(1.5)
                    } else {
                        0.0
                    }
                })
                .collect();
            let b: Vec<f64> = (1..=classes).map(|p| (p as f64 * 0.7).cos()).collect();
            for gamma in [0.0, 0.01, 3.0, 1e4] {
                let mut inv_diag = vec![0.0; classes];
                BreakupOperator::shifted_inverse_diagonal(&rates, gamma, &mut inv_diag);
                let mut x = b.clone();
                op.solve_shifted(&rates, gamma, &inv_diag, &mut x);
                let mut ax = vec![0.0; classes];
                op.apply(&rates, &x, &mut ax);
                let scale = x
                    .iter()
                    .zip(&rates)
                    .map(|(x, r)| (1.0 + gamma * r) * x.abs())
                    .fold(1.0, f64::max);
                for p in 0..classes {
                    let back = x[p] - gamma * ax[p];
                    assert!(
                        (back - b[p]).abs() <= 1e-13 * scale,
                        "{kernel:?} gamma={gamma} p={}: {back} vs {}",
                        p + 1,
                        b[p]
                    );
                }
            }
        }
    }

    #[test]
    fn bad_tables_are_rejected() {
        let err = KernelTable::new(3, vec![0.0; 8]).unwrap_err().to_string();
        assert!(err.contains("3 x 3"), "{err}");
        // beta(1, 2) = 1 loses half the mass of a parent of 2.
        let mut beta = vec![0.0; 9];
        beta[1] = 1.0;
        let err = KernelTable::new(3, beta).unwrap_err().to_string();
        assert!(err.contains("column q=2"), "{err}");
        // A fragment as large as its parent.
        let mut beta = vec![0.0; 9];
        beta[4] = 1.0;
        let err = KernelTable::new(3, beta).unwrap_err().to_string();
        assert!(err.contains("smaller than its parent"), "{err}");
        let mut beta = vec![0.0; 9];
        beta[1] = f64::NAN;
        assert!(KernelTable::new(3, beta).is_err());
        assert!(Kernel::from_name("quaternary").is_err());
        assert!(Kernel::Ternary.compile(0).is_err());
    }
}
