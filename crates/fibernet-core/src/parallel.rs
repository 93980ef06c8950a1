//! How many threads an element loop may use, and the loop itself.
//!
//! An assembly pass splits in two. The element kernels (the corotational
//! state of every beam: a square root, an `atan2`, the local forces and the
//! element energy) depend on their own element only, so they may run on
//! several threads, each element's result written to its own slot
//! ([`fill_pair`]). The sums (energy, forces, tangent) then run on one
//! thread in element order, exactly as a sequential pass adds them: the
//! result is bit-identical for any number of threads (tested in
//! `tests/it/parallel.rs`).
//!
//! The sums stay on one thread because splitting them did not pay on the
//! 2-core machine the project is measured on: parts that own contiguous
//! node and value ranges (each entry still summed in element order) share a
//! third of a network's elements, since node numbers do not follow space,
//! and the run was no faster (docs/history/benchmarks-log.md, "Parallel
//! assembly, measured").
//!
//! The number of threads is scoped to the calling thread: a scene that runs
//! alone (`fibernet run`, `bench`, `sweep -j 1`, the Python package) asks
//! for [`available`] threads with [`with_threads`]; scenes solved side by
//! side keep one each.

use std::cell::Cell;

thread_local! {
    static THREADS: Cell<usize> = const { Cell::new(1) };
}

/// The fewest elements each thread of a split loop gets: for fewer,
/// starting a thread (about 20 us) outweighs what it saves. A loop of fewer
/// than twice this runs on the calling thread alone.
pub const MIN_ELEMENTS: usize = 4096;

/// The threads this thread's element loops may use (1 unless inside
/// [`with_threads`]).
pub fn threads() -> usize {
    THREADS.with(Cell::get)
}

/// Run `f` with element loops on `n` threads (at least 1), restoring the
/// setting after. The threads are started per loop ([`run_parts`]), so a
/// scene solved on a pool's thread (a sweep's) reaches the cores too.
pub fn with_threads<R>(n: usize, f: impl FnOnce() -> R) -> R {
    let before = THREADS.with(|t| t.replace(n.max(1)));
    struct Restore(usize);
    impl Drop for Restore {
        fn drop(&mut self) {
            THREADS.with(|t| t.set(self.0));
        }
    }
    let _restore = Restore(before);
    f()
}

/// The threads a scene that runs alone may use: `FIBERNET_THREADS` when it
/// is set to a whole number of at least 1, else the machine's cores (1 when
/// unknown).
pub fn available() -> usize {
    std::env::var("FIBERNET_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n >= 1)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Run `work` on each item of `items`, the first on the calling thread and
/// each other on a thread of its own, returning when all are done.
///
/// Scoped threads, started for the call: on a machine of few cores a pool's
/// workers that spin for work between calls take the cores from the solver's
/// own thread and the writer (measured: a rayon pool made a 2-core run 20 %
/// slower than one thread); a start costs about 20 us against the
/// milliseconds of an assembly.
pub fn run_parts<W: Send>(items: Vec<W>, work: impl Fn(W) + Sync) {
    let work = &work;
    std::thread::scope(|s| {
        let mut items = items.into_iter();
        let first = items.next();
        for w in items {
            s.spawn(move || work(w));
        }
        if let Some(w) = first {
            work(w);
        }
    });
}

/// `0..n` cut into `parts` contiguous ranges of about equal length.
pub fn even_bounds(n: usize, parts: usize) -> Vec<usize> {
    let parts = parts.max(1);
    (0..=parts).map(|t| n * t / parts).collect()
}

/// The parts a loop of `n` elements is split into on [`threads`] threads:
/// at most one per [`MIN_ELEMENTS`] elements, so that every thread started
/// has at least that many.
fn parts(n: usize) -> usize {
    threads().min(n / MIN_ELEMENTS).max(1)
}

/// Fill `(a[e], b[e]) = kernel(e)` for every element, in [`parts`]
/// contiguous parts at once. Each slot depends on its own index only, so
/// the result does not depend on the threads.
pub fn fill_pair<A: Send, B: Send>(
    a: &mut [A],
    b: &mut [B],
    kernel: impl Fn(usize) -> (A, B) + Sync,
) {
    assert_eq!(a.len(), b.len(), "fill_pair needs slices of one length");
    let t = parts(a.len());
    if t > 1 {
        let bounds = even_bounds(a.len(), t);
        let mut items = Vec::with_capacity(t);
        let (mut ra, mut rb) = (a, b);
        for w in bounds.windows(2) {
            let (ha, ta) = ra.split_at_mut(w[1] - w[0]);
            let (hb, tb) = rb.split_at_mut(w[1] - w[0]);
            items.push((w[0], ha, hb));
            (ra, rb) = (ta, tb);
        }
        run_parts(items, |(start, ca, cb)| {
            for (k, (sa, sb)) in ca.iter_mut().zip(cb.iter_mut()).enumerate() {
                (*sa, *sb) = kernel(start + k);
            }
        });
    } else {
        for (e, (sa, sb)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
            (*sa, *sb) = kernel(e);
        }
    }
}
