//! Splitting the O(n) work of a step over threads, deterministically.
//!
//! Every per-step kernel (prediction, correction, update, rescaling) works on a *view*: the
//! slices of the arrays it reads and writes, all of the same length `n`. Arrays of at least
//! [`PARALLEL_MIN`] components are split in halves at multiples of [`CHUNK`], recursively, down
//! to pieces of at most `CHUNK`, which rayon runs in parallel; the results of the pieces (the lane
//! sums of the norms) are combined left to right up the same tree. The tree depends on `n` only,
//! so the numbers are identical whatever the number of threads, and shorter arrays are one piece,
//! computed exactly as a plain loop would.
//!
//! On x86-64 processors with AVX2 the kernels run in a copy compiled for AVX2, chosen at run time
//! ([`crate::simd`]).

/// Components per piece of a split array.
pub(crate) const CHUNK: usize = 16_384;
/// Arrays at least this long are split and processed in parallel.
pub(crate) const PARALLEL_MIN: usize = 2 * CHUNK;

/// A set of equally long slices that can be cut at a common index.
pub(crate) trait Split: Sized + Send {
    /// The common length.
    fn len(&self) -> usize;
    /// The views of `[0, mid)` and `[mid, len)`.
    fn split_at(self, mid: usize) -> (Self, Self);
}

/// `leaf` on the pieces of `view`, their results combined by `combine` in index order.
pub(crate) fn reduce<V, R, L, C>(view: V, leaf: &L, combine: &C) -> R
where
    V: Split,
    R: Send,
    L: Fn(V) -> R + Sync,
    C: Fn(R, R) -> R + Sync,
{
    if view.len() < PARALLEL_MIN {
        leaf(view)
    } else {
        split_reduce(view, leaf, combine)
    }
}

fn split_reduce<V, R, L, C>(view: V, leaf: &L, combine: &C) -> R
where
    V: Split,
    R: Send,
    L: Fn(V) -> R + Sync,
    C: Fn(R, R) -> R + Sync,
{
    let n = view.len();
    if n <= CHUNK {
        return leaf(view);
    }
    let mid = n.div_ceil(CHUNK) / 2 * CHUNK;
    let (a, b) = view.split_at(mid);
    let (ra, rb) = rayon::join(
        || split_reduce(a, leaf, combine),
        || split_reduce(b, leaf, combine),
    );
    combine(ra, rb)
}

/// `leaf` on the pieces of `view`, for kernels without a result.
pub(crate) fn for_each<V, L>(view: V, leaf: &L)
where
    V: Split,
    L: Fn(V) + Sync,
{
    reduce(view, leaf, &|(), ()| ());
}

/// The first `L` columns of a Nordsieck array (`z_j` is `z[j n .. (j + 1) n]`), or a common
/// range of them.
pub(crate) struct Columns<'a, const L: usize>(pub [&'a mut [f64]; L]);

impl<'a, const L: usize> Columns<'a, L> {
    /// Columns `0 .. L` of `z`, each of length `n`.
    pub fn new(z: &'a mut [f64], n: usize) -> Self {
        let mut it = z[..L * n].chunks_exact_mut(n);
        Columns(std::array::from_fn(|_| it.next().expect("L columns")))
    }
}

impl<const L: usize> Split for Columns<'_, L> {
    fn len(&self) -> usize {
        self.0[0].len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let mut left: [&mut [f64]; L] = std::array::from_fn(|_| <&mut [f64]>::default());
        let mut right: [&mut [f64]; L] = std::array::from_fn(|_| <&mut [f64]>::default());
        for (j, c) in self.0.into_iter().enumerate() {
            let (a, b) = c.split_at_mut(mid);
            left[j] = a;
            right[j] = b;
        }
        (Columns(left), Columns(right))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Pair<'a> {
        x: &'a [f64],
        out: &'a mut [f64],
    }

    impl Split for Pair<'_> {
        fn len(&self) -> usize {
            self.x.len()
        }
        fn split_at(self, mid: usize) -> (Self, Self) {
            let (xa, xb) = self.x.split_at(mid);
            let (oa, ob) = self.out.split_at_mut(mid);
            (Pair { x: xa, out: oa }, Pair { x: xb, out: ob })
        }
    }

    fn run(n: usize) -> (f64, Vec<f64>, usize) {
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 + 1e-9)
            .collect();
        let mut out = vec![0.0; n];
        let pieces = std::sync::atomic::AtomicUsize::new(0);
        let sum = reduce(
            Pair {
                x: &x,
                out: &mut out,
            },
            &|p: Pair<'_>| {
                assert!(p.x.len() <= CHUNK || p.x.len() < PARALLEL_MIN);
                pieces.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let mut s = 0.0;
                for (o, v) in p.out.iter_mut().zip(p.x) {
                    *o = v * v;
                    s += v * v;
                }
                s
            },
            &|a, b| a + b,
        );
        (sum, out, pieces.into_inner())
    }

    /// Every component is visited once, pieces respect the chunk size, and the sum is the same
    /// bit for bit on one thread and on four.
    #[test]
    fn split_is_complete_and_deterministic() {
        for n in [
            10,
            PARALLEL_MIN - 1,
            PARALLEL_MIN,
            3 * CHUNK + 17,
            10 * CHUNK,
        ] {
            let (sum, out, pieces) = run(n);
            let expected = if n < PARALLEL_MIN {
                1
            } else {
                n.div_ceil(CHUNK)
            };
            assert_eq!(pieces, expected, "n = {n}");
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 + 1e-9)
                .collect();
            for (o, v) in out.iter().zip(&x) {
                assert_eq!(*o, v * v);
            }
            for threads in [1, 4] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let (s, _, _) = pool.install(|| run(n));
                assert_eq!(s.to_bits(), sum.to_bits(), "n = {n}, {threads} threads");
            }
        }
    }
}
