//! Range pruning (thesis 5.1.2, 5.2.4: "removing values that only resulted
//! in failures"): a kept parameter's search range is cut into equal bins,
//! and the outer bins in which every trial failed are dropped, from each end
//! inwards up to the first bin with a success. An empty bin stops the walk
//! (no trial there is no evidence of failure), and a range where no bin has
//! a success is left whole.

/// A parameter's range after pruning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pruned {
    pub min: f64,
    pub max: f64,
    /// Bins dropped at the low and the high end.
    pub dropped_low: usize,
    pub dropped_high: usize,
    /// No trial in the range succeeded (the range is kept whole).
    pub all_failed: bool,
}

/// Prunes `[min, max]` cut into `bins` bins, given each trial's (value, success).
pub fn prune(min: f64, max: f64, bins: usize, trials: &[(f64, bool)]) -> Pruned {
    let bins = bins.max(1);
    let width = (max - min) / bins as f64;
    // Per bin: (trials, successes).
    let mut counts = vec![(0usize, 0usize); bins];
    for &(value, success) in trials {
        let bin = if width > 0.0 {
            (((value - min) / width).floor().max(0.0) as usize).min(bins - 1)
        } else {
            0
        };
        counts[bin].0 += 1;
        counts[bin].1 += usize::from(success);
    }
    let whole = Pruned { min, max, dropped_low: 0, dropped_high: 0, all_failed: false };
    if counts.iter().all(|&(_, s)| s == 0) {
        return Pruned { all_failed: true, ..whole };
    }
    let failing = |&(n, s): &(usize, usize)| n > 0 && s == 0;
    let low = counts.iter().take_while(|c| failing(c)).count();
    let high = counts.iter().rev().take_while(|c| failing(c)).count();
    // A bin with a success exists, so low + high < bins.
    Pruned {
        min: if low == 0 { min } else { min + low as f64 * width },
        max: if high == 0 { max } else { max - high as f64 * width },
        dropped_low: low,
        dropped_high: high,
        all_failed: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drops_always_failing_outer_bins_and_keeps_the_rest() {
        // [0, 10] in 5 bins of 2: bin 0 always fails, bin 1 mixed, bin 2
        // always fails (inner: kept), bin 3 always fails, bin 4 is empty
        // (no evidence: it stops the walk from the high end).
        let trials =
            [(0.5, false), (1.9, false), (2.5, true), (3.0, false), (4.5, false), (7.0, false)];
        let pruned = prune(0.0, 10.0, 5, &trials);
        assert_eq!(
            pruned,
            Pruned { min: 2.0, max: 10.0, dropped_low: 1, dropped_high: 0, all_failed: false }
        );
        // With trials in the last bin, failing ones, the high end goes too.
        let trials = [(0.5, false), (2.5, true), (4.5, false), (7.0, true), (9.0, false)];
        assert_eq!(
            prune(0.0, 10.0, 5, &trials),
            Pruned { min: 2.0, max: 8.0, dropped_low: 1, dropped_high: 1, all_failed: false }
        );
        // Negative ranges, values on the upper edge fall in the last bin.
        assert_eq!(prune(-40.0, -20.0, 4, &[(-40.0, true), (-20.0, false)]).max, -25.0);
        let none = prune(0.0, 1.0, 4, &[(0.1, false), (0.9, false)]);
        assert!(none.all_failed && none.min == 0.0 && none.max == 1.0);
    }
}
