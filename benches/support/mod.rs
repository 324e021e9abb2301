//! Timing shared by the benchmarks.

use std::time::Instant;

/// The least wall time, s, of each of `items` pieces of work over `rounds` rounds in which they
/// take turns (`work(i)` runs piece `i`): a load that comes and goes on a shared machine then
/// slows all of them alike instead of one.
pub fn least_taking_turns(rounds: usize, items: usize, mut work: impl FnMut(usize)) -> Vec<f64> {
    let mut least = vec![f64::INFINITY; items];
    for _ in 0..rounds {
        for (i, least) in least.iter_mut().enumerate() {
            let clock = Instant::now();
            work(i);
            *least = least.min(clock.elapsed().as_secs_f64());
        }
    }
    least
}
