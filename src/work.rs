//! A count of elementary steps (a link or joint visited, a tree edge followed), kept
//! per thread, so tests can assert that a stage is near-linear in the size of the
//! tree without timing anything: the count for 10,000 links must stay within a
//! constant factor of the count for 1,000. Counting is one thread-local add.

use std::cell::Cell;

thread_local! {
    static STEPS: Cell<u64> = const { Cell::new(0) };
}

/// Records `n` steps.
#[inline]
pub fn steps(n: usize) {
    STEPS.with(|s| s.set(s.get().wrapping_add(n as u64)));
}

/// Steps recorded on this thread while `f` ran.
pub fn counted<T>(f: impl FnOnce() -> T) -> (T, u64) {
    let before = STEPS.with(Cell::get);
    let out = f();
    (out, STEPS.with(Cell::get).wrapping_sub(before))
}
