//! When a walking trial may end before its duration (thesis 8.5.4): once
//! the gait is periodic and the running means of the watched features
//! (the objectives) have settled, more walking would only repeat what the
//! features already say.
//!
//! Periods are read from the left foot's touchdowns (a touchdown counts
//! after the foot was off the floor for at least [`MIN_SWING`]): a period
//! is one touchdown to the next, or to the one after when the foot touches
//! down twice per cycle. The gait is periodic when its last `periods`
//! periods last the same within [`PERIOD_TOLERANCE`]; it is steady when,
//! besides, every watched running mean at the ends of those periods stays
//! within `tolerance` (relative) of its latest value. A gait that never
//! lifts its feet, or with a watched mean that keeps drifting (a speed near
//! zero, a torso drifting off its path in `traj_mse`), runs its full
//! duration.
//!
//! On a ramp, periods count only once the torso is past the foot of the
//! incline, but the running means still average the run-up too: a few
//! periods on the incline move them little, so a ramp walk may end with
//! features that are partly the run-up's.

use features::FeatureSet;
use serde::{Deserialize, Serialize};

/// Shortest time off the floor that makes the next contact a touchdown, s
/// (shorter breaks are contacts chattering during stance).
pub const MIN_SWING: f64 = 0.05;
/// Largest relative difference of a stride from the strides' mean for the
/// gait to count as periodic.
pub const PERIOD_TOLERANCE: f64 = 0.05;

/// How long a trial runs.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The whole duration, unless it falls.
    #[default]
    Full,
    /// Until the gait is steady (or the duration, or a fall).
    Steady(Steady),
}

impl Stop {
    pub fn is_full(&self) -> bool {
        *self == Stop::Full
    }
}

/// The steady stop's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Steady {
    /// Largest relative change of a watched running mean over the last
    /// `periods` periods.
    pub tolerance: f64,
    /// Periods over which the gait must repeat and the means hold.
    pub periods: u32,
    /// The features whose running means must settle.
    pub watch: FeatureSet,
}

impl Steady {
    /// The defaults: 1 % over 3 strides.
    pub const TOLERANCE: f64 = 0.01;
    pub const PERIODS: u32 = 3;
}

/// Touchdowns of the left foot a gait period may take: one, or two when
/// the foot touches down twice per cycle (e.g. rocks off and back onto it).
const MAX_TOUCHDOWNS_PER_PERIOD: usize = 2;

/// Watches one walk for a steady gait.
pub(crate) struct SteadyWatch {
    settings: Steady,
    touching: bool,
    /// When the left foot last left the floor.
    lifted_at: Option<f64>,
    /// The last touchdowns counted: time and the watched running means.
    marks: Vec<(f64, Vec<f64>)>,
}

impl SteadyWatch {
    pub fn new(settings: Steady) -> SteadyWatch {
        let capacity = MAX_TOUCHDOWNS_PER_PERIOD * settings.periods as usize + 1;
        SteadyWatch {
            settings,
            touching: true,
            lifted_at: None,
            marks: Vec::with_capacity(capacity),
        }
    }

    /// After a physics step at `time`: whether the left foot bears weight;
    /// whether the gait may count periods here (a ramp's are counted on the
    /// incline only); the watched running means so far (asked for at
    /// touchdowns only; `None` while one is undefined). True once steady.
    pub fn step(
        &mut self,
        time: f64,
        touching: bool,
        counting: bool,
        means: impl FnOnce() -> Option<Vec<f64>>,
    ) -> bool {
        let was_touching = std::mem::replace(&mut self.touching, touching);
        if was_touching && !touching {
            self.lifted_at = Some(time);
        }
        let touchdown = !was_touching
            && touching
            && self.lifted_at.is_some_and(|lifted| time - lifted >= MIN_SWING);
        if !touchdown {
            return false;
        }
        match counting.then(means).flatten() {
            Some(means) => {
                if self.marks.len() == self.marks.capacity() {
                    self.marks.remove(0);
                }
                self.marks.push((time, means));
            }
            None => self.marks.clear(),
        }
        (1..=MAX_TOUCHDOWNS_PER_PERIOD).any(|per_period| self.steady(per_period))
    }

    /// Whether the last `periods` periods of `per_period` touchdowns each
    /// last the same, and the means at their ends hold.
    fn steady(&self, per_period: usize) -> bool {
        let periods = self.settings.periods as usize;
        let Some(first) = self.marks.len().checked_sub(periods * per_period + 1) else {
            return false;
        };
        let ends: Vec<&(f64, Vec<f64>)> = self.marks[first..].iter().step_by(per_period).collect();
        let lengths: Vec<f64> = ends.windows(2).map(|w| w[1].0 - w[0].0).collect();
        let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
        let periodic =
            lengths.iter().all(|length| (length - mean).abs() <= PERIOD_TOLERANCE * mean);
        let (_, last) = ends.last().expect("periods + 1 ends");
        let tolerance = self.settings.tolerance;
        periodic
            && ends.iter().all(|(_, means)| {
                means
                    .iter()
                    .zip(last)
                    .all(|(mean, latest)| (mean - latest).abs() <= tolerance * latest.abs())
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> Steady {
        Steady { tolerance: 0.01, periods: 3, watch: FeatureSet::of(["v_mean"]).unwrap() }
    }

    /// Feeds a walk of strides of `stride` s (the foot off the floor for the
    /// first 40 % of each), steps of 1 ms, with the running mean `mean(t)`;
    /// the time it is found steady.
    fn steady_at(
        stride: impl Fn(usize) -> f64,
        mean: impl Fn(f64) -> f64,
        until: f64,
    ) -> Option<f64> {
        let mut watch = SteadyWatch::new(settings());
        let (mut start, mut k, mut t) = (0.0, 0, 0.0);
        while t < until {
            let length = stride(k);
            if t >= start + length {
                start += length;
                k += 1;
            }
            let touching = t - start >= 0.4 * length;
            if watch.step(t, touching, true, || Some(vec![mean(t)])) {
                return Some(t);
            }
            t += 0.001;
        }
        None
    }

    #[test]
    fn a_periodic_gait_with_settled_means_is_steady_after_its_periods() {
        // The mean converges like 1/t: within 1 % over 3 strides after a few.
        let at = steady_at(|_| 0.5, |t| 0.1 + 0.02 / (t + 0.1), 20.0).expect("steady");
        assert!(at > 1.5 && at < 10.0, "{at}");
    }

    #[test]
    fn drifting_means_or_irregular_strides_are_not_steady() {
        assert_eq!(steady_at(|_| 0.5, |t| 0.01 * t, 20.0), None, "a mean that keeps growing");
        // A cycle of three strides, 0.4, 0.5 and 0.7 s: no period of one or two.
        let irregular = |k: usize| [0.4, 0.5, 0.7][k % 3];
        assert_eq!(steady_at(irregular, |_| 0.1, 20.0), None, "a cycle of three strides");
        // Alternating 0.3 and 0.7 s: periodic over two strides only.
        let alternating = |k: usize| if k.is_multiple_of(2) { 0.3 } else { 0.7 };
        let at = steady_at(alternating, |_| 0.1, 20.0).expect("a period of two strides");
        // Touchdowns (40 % of a stride in the air) 0.12 and 0.58 s into
        // each second, 0.46 and 0.54 s apart: the seventh, at 3.12 s, ends
        // three periods of 1 s.
        assert!((at - 3.12).abs() < 0.01, "{at}");
    }

    #[test]
    fn chatter_is_not_a_touchdown() {
        let mut watch = SteadyWatch::new(settings());
        // Contact lost for 10 ms every 0.5 s: never a stride.
        for step in 0..20_000 {
            let t = step as f64 * 0.001;
            let touching = (t % 0.5) > 0.01;
            assert!(!watch.step(t, touching, true, || Some(vec![0.1])));
        }
        assert!(watch.marks.is_empty());
    }

    #[test]
    fn periods_count_only_where_counting_and_with_defined_means() {
        let mut watch = SteadyWatch::new(settings());
        let mut steady = None;
        for step in 0..20_000 {
            let t = step as f64 * 0.001;
            let touching = (t % 0.5) >= 0.2;
            // Not counting before 5 s, and no mean between 6 and 7 s.
            let mean = (!(6.0..7.0).contains(&t)).then(|| vec![0.1]);
            if watch.step(t, touching, t >= 5.0, || mean) {
                steady = Some(t);
                break;
            }
        }
        // Touchdowns at 7.2, 7.7, 8.2, 8.7 s: the fourth makes 3 strides.
        let at = steady.expect("steady");
        assert!((at - 8.7).abs() < 0.01, "{at}");
    }
}
