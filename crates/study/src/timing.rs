//! In-process timing of one method on one grasp: the study's only clock.
//!
//! Every solve of the first pass is timed alone (its answer is kept, for accuracy and for
//! [`verify`](sfc_core::verify)); a slow method's first pass stops early once the budget is spent
//! and it has `min_samples` samples. Then, while the budget lasts, the wrenches are solved again in
//! chunks long enough (about [`CHUNK_NS`]) that the clock's own cost is negligible, each chunk
//! giving one sample `chunk time / solves`. The very first solve of a method is a warm-up and
//! is not a sample. Single-threaded: the caller runs timings one at a time, never in parallel.

use sfc_core::{DistributeError, Distribution, Distributor, Wrench};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Chunks of repeated solves last about this long (ns), so that reading the clock (tens of ns)
/// costs under 0.1%.
pub const CHUNK_NS: f64 = 50_000.0;

/// How long to keep timing one method on one grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Stop repeating after this long (the first pass always runs in full).
    pub time: Duration,
    /// At least this many samples, whatever the time.
    pub min_samples: usize,
    /// At most this many samples.
    pub max_samples: usize,
}

/// What one timing run returns.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The first pass's answers, in the order of the wrenches: all of them, or fewer for a method
    /// so slow that the budget ran out first.
    pub first: Vec<Result<Distribution, DistributeError>>,
    /// Time per solve (ns), one entry per sample.
    pub samples_ns: Vec<f64>,
}

/// Times `method` on `wrenches` (not empty) within `budget`.
pub fn measure(method: &mut dyn Distributor, wrenches: &[Wrench], budget: &Budget) -> Measured {
    let start = Instant::now();
    let mut first = Vec::with_capacity(wrenches.len());
    let mut samples_ns = Vec::new();
    for (i, w) in wrenches.iter().enumerate() {
        let t0 = Instant::now();
        let r = method.distribute(black_box(w));
        let dt = t0.elapsed().as_nanos() as f64;
        if i > 0 {
            samples_ns.push(dt);
        }
        first.push(r);
        if samples_ns.len() >= budget.min_samples && start.elapsed() >= budget.time {
            break;
        }
    }
    if wrenches.is_empty() {
        return Measured { first, samples_ns };
    }
    let typical = crate::stats::median(&samples_ns)
        .unwrap_or_else(|| start.elapsed().as_nanos() as f64)
        .max(1.0);
    let chunk = ((CHUNK_NS / typical).ceil() as usize).clamp(1, 1 << 20);
    let mut next = 0;
    while samples_ns.len() < budget.max_samples
        && (start.elapsed() < budget.time || samples_ns.len() < budget.min_samples)
    {
        let t0 = Instant::now();
        for _ in 0..chunk {
            black_box(method.distribute(black_box(&wrenches[next])).ok());
            next = (next + 1) % wrenches.len();
        }
        samples_ns.push(t0.elapsed().as_nanos() as f64 / chunk as f64);
    }
    Measured { first, samples_ns }
}
