//! Per-instant timing of online methods: `graspforce bench`'s harness.
//!
//! Performance lives in benchmarks, never in tests: nothing here asserts a time.
//!
//! One pass through the wrench sequence records, for every instant, the warm-start state
//! it begins from (the previous instant's solution, as in a controller). Each instant is
//! then timed as a batch of repetitions that restore that state before every solve, long
//! enough (about 2 µs) for the clock's own cost not to matter. Batches repeat over rounds
//! until a time budget is spent; each instant's time is the median over rounds, and the
//! distribution over instants gives the median, 99th percentile and maximum. Whole
//! sequential passes, timed as one, give the mean. Several methods are measured
//! interleaved, round by round.

use graspforce::{AllVertices, Method, PaperWalk, Result, Simplex, Solution, Vec6, Walk};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// A method whose warm start can be saved and restored, so that each instant can be timed
/// alone from the state the sequence leaves it in.
pub trait Replay: Method {
    /// The warm start the next instant begins from (a basis or a vertex index).
    fn state(&self) -> Option<u32>;
    /// Restores a state returned by [`Replay::state`].
    fn restore(&mut self, state: Option<u32>);
}

impl Replay for Walk<'_> {
    fn state(&self) -> Option<u32> {
        self.warm_start()
    }
    fn restore(&mut self, state: Option<u32>) {
        self.set_warm_start(state);
    }
}

impl Replay for PaperWalk<'_> {
    fn state(&self) -> Option<u32> {
        Some(self.warm_start())
    }
    fn restore(&mut self, state: Option<u32>) {
        self.set_warm_start(state.unwrap_or(0));
    }
}

/// Methods that keep no state between instants.
macro_rules! stateless {
    ($($t:ident),*) => {$(
        impl Replay for $t<'_> {
            fn state(&self) -> Option<u32> {
                None
            }
            fn restore(&mut self, _: Option<u32>) {}
        }
    )*};
}
stateless!(AllVertices, Simplex);

/// Per-instant times of one method, in nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Median over instants.
    pub median_ns: f64,
    /// 99th percentile over instants.
    pub p99_ns: f64,
    /// Slowest instant.
    pub max_ns: f64,
    /// Whole sequential passes, divided by their instants (for cold starts: the median).
    pub mean_ns: f64,
    /// Rounds of batches measured.
    pub passes: usize,
}

/// How long to measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Stop after this much measuring time, once `min_passes` are done.
    pub time: Duration,
    /// At least this many passes.
    pub min_passes: usize,
    /// At most this many passes.
    pub max_passes: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            time: Duration::from_millis(300),
            min_passes: 3,
            max_passes: 200,
        }
    }
}

/// What to time: a method, the wrenches it solves, and whether each solve starts cold
/// (no warm start) or from the state the sequence leaves it in.
pub struct Workload<'m, 'w> {
    /// The method.
    pub method: &'m mut dyn Replay,
    /// The wrenches, in order.
    pub wrenches: &'w [Vec6],
    /// True: forget the warm start before every solve.
    pub cold: bool,
}

/// Times several workloads, interleaved round by round so that a slow spell of the
/// machine affects them alike and their ratios stay meaningful.
///
/// A warm workload first runs its sequence twice (the teapot trajectory is periodic, so
/// the first instant of the second pass is warm too), recording the state each instant
/// starts from; its mean comes from whole sequential passes timed as one.
pub fn time_interleaved(
    workloads: &mut [Workload<'_, '_>],
    out: &mut Solution,
    budget: &Budget,
) -> Result<Vec<Timing>> {
    let mut plans = Vec::with_capacity(workloads.len());
    for wl in workloads.iter_mut() {
        let states = if wl.cold {
            vec![None; wl.wrenches.len()]
        } else {
            wl.method.reset();
            for w in wl.wrenches {
                wl.method.solve(w, out)?;
            }
            let mut states = Vec::with_capacity(wl.wrenches.len());
            for w in wl.wrenches {
                states.push(wl.method.state());
                wl.method.solve(w, out)?;
            }
            states
        };
        // Repetitions per batch: about 2 µs of work, from a first estimate.
        let probe = wl.wrenches.len().clamp(1, 50);
        let a = Instant::now();
        for (w, &s) in wl.wrenches.iter().zip(&states).take(probe) {
            wl.method.restore(s);
            wl.method.solve(w, out)?;
        }
        let each = a.elapsed().as_nanos() as f64 / probe as f64;
        let reps = ((2000.0 / each.max(1.0)).ceil() as usize).clamp(1, 256);
        plans.push((states, reps, vec![Vec::new(); wl.wrenches.len()]));
    }
    let start = Instant::now();
    let mut rounds = 0;
    while rounds < budget.min_passes
        || (start.elapsed() < budget.time && rounds < budget.max_passes)
    {
        for (wl, (states, reps, samples)) in workloads.iter_mut().zip(plans.iter_mut()) {
            for ((w, &s), samples) in wl.wrenches.iter().zip(states.iter()).zip(samples) {
                let a = Instant::now();
                for _ in 0..*reps {
                    wl.method.restore(s);
                    wl.method.solve(black_box(w), out)?;
                    black_box(&out.sigma);
                }
                samples.push(a.elapsed().as_nanos() as f64 / *reps as f64);
            }
        }
        rounds += 1;
    }
    let mut timings = Vec::with_capacity(workloads.len());
    for (wl, (_, _, mut samples)) in workloads.iter_mut().zip(plans) {
        let mut per_instant: Vec<f64> = samples.iter_mut().map(|s| median(s)).collect();
        per_instant.sort_by(f64::total_cmp);
        let median_ns = percentile(&per_instant, 0.5);
        let mean_ns = if wl.cold {
            per_instant.iter().sum::<f64>() / per_instant.len().max(1) as f64
        } else {
            let mut means = Vec::new();
            for _ in 0..rounds.clamp(1, 5) {
                let a = Instant::now();
                for w in wl.wrenches {
                    wl.method.solve(black_box(w), out)?;
                }
                means.push(a.elapsed().as_nanos() as f64 / wl.wrenches.len().max(1) as f64);
            }
            median(&mut means)
        };
        timings.push(Timing {
            median_ns,
            p99_ns: percentile(&per_instant, 0.99),
            max_ns: per_instant.last().copied().unwrap_or(0.0),
            mean_ns,
            passes: rounds,
        });
    }
    Ok(timings)
}

/// The median of `v` (sorted in place).
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    percentile(v, 0.5)
}

/// Nearest-rank percentile of sorted values.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.5), 50.0);
        assert_eq!(percentile(&v, 0.99), 99.0);
        assert_eq!(percentile(&v, 1.0), 100.0);
        assert_eq!(percentile(&[3.0], 0.99), 3.0);
        assert_eq!(median(&mut [5.0, 1.0, 3.0]), 3.0);
    }
}
