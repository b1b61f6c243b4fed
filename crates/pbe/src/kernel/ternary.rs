//! The ternary kernel's right-hand side and shifted solve, specialised: one pass over the classes
//! in groups of four parents, with the fragment coefficients written out instead of read from the
//! compressed columns of the generic operator.
//!
//! The parents `4m, 4m+1, 4m+2, 4m+3` (`m >= 1`) all break into classes among `m, m+1` and
//! `2m, 2m+1, 2m+2`. With their death rates `r_0 .. r_3` (`r_j = f_{4m+j} n_{4m+j}`, or
//! `gamma f_{4m+j} x_{4m+j}` in the solve), the table of [`super::Kernel::Ternary`] summed over
//! the group gives
//!
//! ```text
//! class 2m     : r_0 + r_1 / 2
//! class 2m + 1 : (r_1 + r_2 + r_3) / 2
//! class 2m + 2 : (r_2 + r_3) / 2
//! class m      : 2 r_0 + 3/2 (r_1 + r_2) + r_3 / 2
//! class m + 1  : (r_1 + r_2) / 2 + 3/2 r_3
//! ```
//!
//! (three fragments and the parent's mass per parent, checked in the tests against the generic
//! operator built from [`super::Kernel::ternary_daughters`]). The groups are complete up to the
//! largest `m` with `4m + 3 <= P`; the last one to three parents are scattered one by one.
//!
//! Order of the passes. Every fragment is smaller than its parent, and for `m >= 2` the classes a
//! group feeds (`<= 2m + 2`) lie below the group's own (`>= 4m`); only group 1 feeds one of its
//! own classes (parents 6 and 7 give fragments of size 4). So
//!
//! - the right-hand side runs upwards: a group sets its own classes to `-r_j` (no earlier group
//!   has touched them), then adds its fragments to classes already set;
//! - the back substitution of `(I - gamma A) x = b` runs downwards: every contribution to a group
//!   comes from larger parents, already final; group 1 goes parent by parent, 7 to 4.

/// Adds the fragments of one parent of size `q >= 4` breaking at rate `r` to `out` (index `p - 1`).
#[inline]
fn scatter_parent(q: usize, r: f64, out: &mut [f64]) {
    let m = q / 4;
    // Indices of the classes 2m and m.
    let (h, k) = (2 * m - 1, m - 1);
    match q % 4 {
        0 => {
            out[h] += r;
            out[k] += 2.0 * r;
        }
        1 => {
            out[h] += 0.5 * r;
            out[h + 1] += 0.5 * r;
            out[k] += 1.5 * r;
            out[k + 1] += 0.5 * r;
        }
        2 => {
            out[h + 1] += 0.5 * r;
            out[h + 2] += 0.5 * r;
            out[k] += 1.5 * r;
            out[k + 1] += 0.5 * r;
        }
        _ => {
            out[h + 1] += 0.5 * r;
            out[h + 2] += 0.5 * r;
            out[k] += 0.5 * r;
            out[k + 1] += 1.5 * r;
        }
    }
}

/// What the group `m` (parents `4m ..= 4m + 3` breaking at rates `r`) gives to classes
/// `m, m + 1` (`quarter`) and `2m, 2m + 1, 2m + 2` (`half`).
#[inline(always)]
fn group_fragments(r: [f64; 4]) -> ([f64; 2], [f64; 3]) {
    let r12 = r[1] + r[2];
    let quarter = [2.0 * r[0] + 1.5 * r12 + 0.5 * r[3], 0.5 * r12 + 1.5 * r[3]];
    let half = [r[0] + 0.5 * r[1], 0.5 * (r12 + r[3]), 0.5 * (r[2] + r[3])];
    (quarter, half)
}

/// Number of complete groups: the largest `m` with `4m + 3 <= classes` (0 if none).
#[inline]
fn complete_groups(classes: usize) -> usize {
    if classes >= 7 {
        (classes - 3) / 4
    } else {
        0
    }
}

/// `dndt_p = -f_p n_p + sum_{q > p} beta(p, q) f_q n_q` for the ternary kernel.
///
/// Consecutive groups share classes `m + 1` and `2m + 2`: what group `m` gives them is carried
/// to group `m + 1` in registers and added with its own share, so that no class is read back
/// from memory right after it was stored.
pub(super) fn apply(rates: &[f64], n: &[f64], dndt: &mut [f64]) {
    let classes = dndt.len();
    let (rates, n) = (&rates[..classes], &n[..classes]);
    // Classes 1 ..= 3 (they do not break, but keep -f n exactly as the generic operator does).
    for i in 0..classes.min(3) {
        dndt[i] = -rates[i] * n[i];
    }
    let groups = complete_groups(classes);
    let first = classes.min(3);
    let parents = rates[first..]
        .chunks_exact(4)
        .zip(n[first..].chunks_exact(4))
        .take(groups);
    // Shares of classes m + 1 and 2m + 2 from the group before.
    let (mut carry_quarter, mut carry_half) = (0.0, 0.0);
    for (g, (f, nq)) in parents.enumerate() {
        let m = g + 1;
        let r: [f64; 4] = std::array::from_fn(|j| f[j] * nq[j]);
        let own = 4 * m - 1;
        for j in 0..4 {
            dndt[own + j] = -r[j];
        }
        let (quarter, half) = group_fragments(r);
        let (h, k) = (2 * m - 1, m - 1);
        dndt[h] += half[0] + carry_half;
        dndt[h + 1] += half[1];
        dndt[k] += quarter[0] + carry_quarter;
        (carry_quarter, carry_half) = (quarter[1], half[2]);
    }
    if groups >= 1 {
        dndt[groups] += carry_quarter;
        dndt[2 * groups + 1] += carry_half;
    }
    for q in (4 * (groups + 1)).max(4)..=classes {
        let r = rates[q - 1] * n[q - 1];
        dndt[q - 1] = -r;
        scatter_parent(q, r, dndt);
    }
}

/// Solves `(I - gamma A) x = b` in place for the ternary kernel, `inv_diag[p] = 1 / (1 + gamma
/// f_p)`; the shares of classes `m` and `2m` are carried down to group `m - 1` as in [`apply`].
pub(super) fn solve_shifted(rates: &[f64], gamma: f64, inv_diag: &[f64], b: &mut [f64]) {
    let classes = b.len();
    let (rates, inv_diag) = (&rates[..classes], &inv_diag[..classes]);
    let groups = complete_groups(classes);
    let solve_parent = |q: usize, b: &mut [f64]| {
        let x = b[q - 1] * inv_diag[q - 1];
        b[q - 1] = x;
        let r = gamma * rates[q - 1] * x;
        if r != 0.0 {
            scatter_parent(q, r, b);
        }
    };
    for q in ((4 * (groups + 1)).max(4)..=classes).rev() {
        solve_parent(q, b);
    }
    // Shares of classes m and 2m from the group after.
    let (mut carry_quarter, mut carry_half) = (0.0, 0.0);
    for m in (2..=groups).rev() {
        let own = 4 * m - 1;
        let mut r = [0.0; 4];
        for j in 0..4 {
            let x = b[own + j] * inv_diag[own + j];
            b[own + j] = x;
            r[j] = gamma * rates[own + j] * x;
        }
        let (quarter, half) = group_fragments(r);
        let (h, k) = (2 * m - 1, m - 1);
        b[h + 2] += half[2] + carry_half;
        b[h + 1] += half[1];
        b[k + 1] += quarter[1] + carry_quarter;
        (carry_quarter, carry_half) = (quarter[0], half[0]);
    }
    if groups >= 2 {
        // Group 2's shares of classes 2 and 4.
        b[1] += carry_quarter;
        b[3] += carry_half;
    }
    if groups >= 1 {
        for q in (4..=7).rev() {
            solve_parent(q, b);
        }
    }
    for i in (0..classes.min(3)).rev() {
        b[i] *= inv_diag[i];
    }
}
