//! Storage of the nodal coefficients of one time step, reused by every step.
//!
//! A tracking step touches the nodal quadratics of a few tens of thousands of nodes out of
//! hundreds of thousands, and the next step needs them again for new values. Allocating a record
//! per node per step (and freeing it at the next) cost about a tenth of a step; here instead:
//!
//! - one flat arena of `nodes * columns` coefficient records, allocated zeroed once (the operating
//!   system maps its pages on first touch, so only the records a run uses take memory);
//! - records are handed out as *slots* in the order nodes are first used within a step (an atomic
//!   counter), so the memory a step touches stays proportional to the nodes its tracers reach;
//! - per node one atomic word `epoch << 32 | slot`: the node's coefficients are valid for the
//!   current values iff its epoch is the arena's. A new time step advances the epoch, which
//!   invalidates every record in O(1); nothing is freed or cleared.
//!
//! Concurrency: the first thread to need a node claims it (compare-and-swap to `WRITING`), takes
//! a slot, fills it and publishes the slot (release store); a thread that finds the node being
//! written waits for that (a fill is a few hundred multiply-adds). Every record is written once
//! per epoch by one thread, and read only after its publication has been observed (acquire), or
//! after an exclusive borrow ended. The numbers do not depend on which thread fills a record.

use std::cell::UnsafeCell;
use std::fmt;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

use super::givens::NCOEF;

/// The slot value of a node being written in the current epoch.
const WRITING: u32 = u32::MAX;

/// Nodal coefficient records of one value set, `columns` records of `NCOEF` per node used.
pub(crate) struct CoefficientArena {
    columns: usize,
    /// `columns` records per slot.
    records: Box<[UnsafeCell<[f64; NCOEF]>]>,
    /// Per stored node: `epoch << 32 | slot` (or `| WRITING`).
    state: Box<[AtomicU64]>,
    /// Slots handed out in the current epoch.
    next_slot: AtomicU32,
    /// The current epoch, from 1 (state 0 is "epoch 0": never current).
    epoch: u32,
}

// SAFETY: a record is written only by the thread that claimed its node for the current epoch (the
// successful compare-and-swap to WRITING) into a slot no other node holds in that epoch (the
// counter), and read by other threads only after they have observed its publication with acquire
// ordering; `invalidate`, which makes slots reusable, takes `&mut self`.
unsafe impl Sync for CoefficientArena {}

impl fmt::Debug for CoefficientArena {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CoefficientArena")
            .field("nodes", &self.state.len())
            .field("columns", &self.columns)
            .field("epoch", &self.epoch)
            .field("used", &self.next_slot.load(Ordering::Relaxed))
            .finish()
    }
}

impl CoefficientArena {
    /// An arena for `nodes` nodes of `columns` columns, every record invalid.
    pub(crate) fn new(nodes: usize, columns: usize) -> Self {
        assert!(nodes < WRITING as usize, "node count fits a u32 slot");
        // `vec!` of zeros is a zeroed allocation: untouched pages cost no memory.
        let records: Box<[[f64; NCOEF]]> = vec![[0.0; NCOEF]; nodes * columns].into_boxed_slice();
        // SAFETY: `UnsafeCell<T>` has the layout of `T` (repr(transparent)), so the boxed slice
        // is reinterpreted element for element, with the same length and allocation.
        let records =
            unsafe { Box::from_raw(Box::into_raw(records) as *mut [UnsafeCell<[f64; NCOEF]>]) };
        Self {
            columns,
            records,
            state: (0..nodes).map(|_| AtomicU64::new(0)).collect(),
            next_slot: AtomicU32::new(0),
            epoch: 1,
        }
    }

    /// Makes every record invalid (new values): the epoch advances, slots are handed out anew.
    pub(crate) fn invalidate(&mut self) {
        *self.next_slot.get_mut() = 0;
        if self.epoch == WRITING - 1 {
            // After 4e9 steps: restart the epochs so that an old stamp can never look current.
            for s in self.state.iter_mut() {
                *s.get_mut() = 0;
            }
            self.epoch = 1;
        } else {
            self.epoch += 1;
        }
    }

    /// The slot of node `k`'s records, filling them first if this epoch has none: `fit` gives
    /// what `fill` needs (its error is returned and nothing is claimed), `fill` writes the
    /// `columns` records.
    #[inline]
    pub(crate) fn get_or_compute<'a, T: ?Sized + 'a, E>(
        &self,
        k: usize,
        fit: impl FnOnce() -> Result<&'a T, E>,
        fill: impl FnOnce(&T, &mut [[f64; NCOEF]]),
    ) -> Result<u32, E> {
        let epoch = u64::from(self.epoch);
        let state = &self.state[k];
        let mut seen = state.load(Ordering::Acquire);
        if seen >> 32 == epoch && seen as u32 != WRITING {
            return Ok(seen as u32);
        }
        let fit = fit()?;
        let mut fill = Some(fill);
        let mut spins = 0u32;
        loop {
            if seen >> 32 == epoch {
                let slot = seen as u32;
                if slot != WRITING {
                    return Ok(slot);
                }
                // Another thread is filling this node: wait for its release store.
                spins += 1;
                if spins < 64 {
                    std::hint::spin_loop();
                } else {
                    std::thread::yield_now();
                }
                seen = state.load(Ordering::Acquire);
                continue;
            }
            match state.compare_exchange_weak(
                seen,
                epoch << 32 | u64::from(WRITING),
                Ordering::Acquire,
                Ordering::Acquire,
            ) {
                Ok(_) => {
                    let slot = self.next_slot.fetch_add(1, Ordering::Relaxed);
                    debug_assert!((slot as usize) < self.state.len(), "one slot per node");
                    // SAFETY: the claim makes this thread the only writer of `slot` in this
                    // epoch, and nobody reads it before the release store below.
                    let out = unsafe { self.slot_mut(slot) };
                    (fill.take().expect("filled once"))(fit, out);
                    state.store(epoch << 32 | u64::from(slot), Ordering::Release);
                    return Ok(slot);
                }
                Err(now) => seen = now,
            }
        }
    }

    /// The records of `slot`, which [`CoefficientArena::get_or_compute`] returned in this epoch.
    #[inline]
    pub(crate) fn record(&self, slot: u32) -> &[[f64; NCOEF]] {
        let start = slot as usize * self.columns;
        assert!(start + self.columns <= self.records.len(), "slot in range");
        // SAFETY: in range (checked); the slot was published before its number was handed out,
        // and is not written again in this epoch, so shared reads are sound. The pointer comes
        // from the whole slice, so it may cover `columns` consecutive cells.
        unsafe {
            let first = UnsafeCell::raw_get(self.records.as_ptr().add(start));
            std::slice::from_raw_parts(first, self.columns)
        }
    }

    /// The records of `slot` for writing.
    ///
    /// # Safety
    ///
    /// The caller must be the only thread accessing `slot` until it publishes it.
    #[allow(clippy::mut_from_ref)]
    unsafe fn slot_mut(&self, slot: u32) -> &mut [[f64; NCOEF]] {
        let start = slot as usize * self.columns;
        assert!(start + self.columns <= self.records.len(), "slot in range");
        let first = UnsafeCell::raw_get(self.records.as_ptr().add(start));
        std::slice::from_raw_parts_mut(first, self.columns)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    fn fill_for(k: usize, epoch: f64) -> impl FnOnce(&(), &mut [[f64; NCOEF]]) {
        move |_, out| {
            for (c, r) in out.iter_mut().enumerate() {
                *r = std::array::from_fn(|j| epoch * 1000.0 + (k * 10 + c) as f64 + j as f64 * 0.1);
            }
        }
    }

    #[test]
    fn each_node_is_filled_once_per_epoch_and_slots_are_dense() {
        let mut arena = CoefficientArena::new(1000, 3);
        for epoch in 1..4 {
            let fills = AtomicU32::new(0);
            // Every node asked for by several tasks at once.
            let slots: Vec<u32> = (0..8000)
                .into_par_iter()
                .map(|i| {
                    let k = (i * 7919) % 1000;
                    arena
                        .get_or_compute(
                            k,
                            || Ok::<_, ()>(&()),
                            |f, out| {
                                fills.fetch_add(1, Ordering::Relaxed);
                                fill_for(k, epoch as f64)(f, out)
                            },
                        )
                        .unwrap()
                })
                .collect();
            assert_eq!(fills.load(Ordering::Relaxed), 1000, "epoch {epoch}");
            let mut used: Vec<u32> = slots.clone();
            used.sort_unstable();
            used.dedup();
            assert_eq!(used, (0..1000).collect::<Vec<u32>>(), "dense slots");
            for (i, &slot) in slots.iter().enumerate() {
                let k = (i * 7919) % 1000;
                let r = arena.record(slot);
                assert_eq!(r.len(), 3);
                assert_eq!(r[2][1], epoch as f64 * 1000.0 + (k * 10 + 2) as f64 + 0.1);
            }
            arena.invalidate();
        }
    }

    #[test]
    fn a_failing_fit_claims_nothing() {
        let arena = CoefficientArena::new(10, 1);
        let e = arena.get_or_compute(3, || Err::<&(), _>("singular"), fill_for(3, 0.0));
        assert_eq!(e, Err("singular"));
        let slot = arena
            .get_or_compute(3, || Ok::<_, ()>(&()), fill_for(3, 0.0))
            .unwrap();
        assert_eq!(slot, 0);
    }

    #[test]
    fn epochs_wrap_without_a_stale_record_looking_current() {
        let mut arena = CoefficientArena::new(4, 1);
        arena.epoch = WRITING - 1;
        let s = arena
            .get_or_compute(2, || Ok::<_, ()>(&()), fill_for(2, 1.0))
            .unwrap();
        assert_eq!(arena.record(s)[0][0], 1000.0 + 20.0);
        arena.invalidate();
        assert_eq!(arena.epoch, 1);
        let s = arena
            .get_or_compute(2, || Ok::<_, ()>(&()), fill_for(2, 2.0))
            .unwrap();
        assert_eq!(
            arena.record(s)[0][0],
            2000.0 + 20.0,
            "refilled after the wrap"
        );
    }
}
