//! Footsteps of a straight forward walk, and where in its step the gait is
//! at a given time.
//!
//! Footprints are numbered: F₀ is the right foot's starting place, F₁ the
//! left's; F_j for j ≥ 2 are the placements of the walk, alternating right
//! (even j) and left (odd j), `step_length` apart along +x and
//! `step_width` apart across, centred on the starting feet's midpoint. So
//! the right foot's first step is one step length and every later step of
//! either foot is a full stride (two step lengths).
//!
//! Time: standing still for [`Gait::startup`], then step k (k = 0, 1, …)
//! lasts `step_duration`: first double support (both feet down, the weight
//! moves onto F_{k+1}), then single support on F_{k+1} for the fraction
//! `single_support` of the step while the other foot swings from F_k to
//! F_{k+2}.

/// Index of the left foot in per-foot arrays.
pub(crate) const LEFT: usize = 0;
/// Index of the right foot.
pub(crate) const RIGHT: usize = 1;

/// The timing and placement parameters of the walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Gait {
    /// Distance between consecutive footprints along +x, m.
    pub step_length: f64,
    /// Lateral distance between the left and right footprints, m.
    pub step_width: f64,
    /// One step (double + single support), s.
    pub step_duration: f64,
    /// Fraction of a step in single support, in (0, 1).
    pub single_support: f64,
    /// Standing time before the first step, s.
    pub startup: f64,
}

/// Where the gait is at some instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Phase {
    /// Before the first step: both feet on their starting places.
    Startup,
    /// Step `step`, double support, `progress` ∈ [0, 1) through it.
    Double { step: usize, progress: f64 },
    /// Step `step`, single support on F_{step+1}, `progress` ∈ [0, 1).
    Single { step: usize, progress: f64 },
}

/// The footprints and timing of one walk.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Footsteps {
    gait: Gait,
    /// Starting sole centres (x, y), per foot (left, right).
    start: [[f64; 2]; 2],
}

impl Footsteps {
    pub fn new(gait: Gait, start: [[f64; 2]; 2]) -> Self {
        assert!(
            gait.step_duration > 0.0
                && gait.single_support > 0.0
                && gait.single_support < 1.0
                && gait.startup >= 0.0,
            "invalid gait timing {gait:?}"
        );
        Footsteps { gait, start }
    }

    /// Standing time before the first step, s.
    pub fn startup(&self) -> f64 {
        self.gait.startup
    }

    /// Midpoint of the starting feet.
    pub fn start_midpoint(&self) -> [f64; 2] {
        let [left, right] = self.start;
        [(left[0] + right[0]) / 2.0, (left[1] + right[1]) / 2.0]
    }

    /// Which foot stands on footprint `j`.
    pub fn side(j: usize) -> usize {
        if j.is_multiple_of(2) { RIGHT } else { LEFT }
    }

    /// Footprint F_j (sole centre x, y).
    pub fn footprint(&self, j: usize) -> [f64; 2] {
        let side = Footsteps::side(j);
        if j < 2 {
            return self.start[side];
        }
        let [x, y] = self.start_midpoint();
        let across = if side == LEFT { 0.5 } else { -0.5 } * self.gait.step_width;
        [x + (j - 1) as f64 * self.gait.step_length, y + across]
    }

    /// The phase of the gait at `time` (s since the start).
    pub fn phase(&self, time: f64) -> Phase {
        let Gait { step_duration, single_support, startup, .. } = self.gait;
        if time < startup {
            return Phase::Startup;
        }
        let steps = (time - startup) / step_duration;
        let step = steps.floor() as usize;
        let within = steps - step as f64;
        let double = 1.0 - single_support;
        if within < double {
            Phase::Double { step, progress: within / double }
        } else {
            Phase::Single { step, progress: (within - double) / single_support }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn walk() -> Footsteps {
        let gait = Gait {
            step_length: 0.1,
            step_width: 0.12,
            step_duration: 0.6,
            single_support: 0.75,
            startup: 1.0,
        };
        Footsteps::new(gait, [[0.01, 0.07], [0.01, -0.07]])
    }

    #[test]
    fn footprints_alternate_and_advance_by_the_step_length() {
        let steps = walk();
        assert_eq!(steps.footprint(0), [0.01, -0.07]);
        assert_eq!(steps.footprint(1), [0.01, 0.07]);
        for j in 2..10 {
            let [x, y] = steps.footprint(j);
            assert!((x - (0.01 + (j - 1) as f64 * 0.1)).abs() < 1e-12, "F{j} x = {x}");
            let expected = if Footsteps::side(j) == LEFT { 0.06 } else { -0.06 };
            assert!((y - expected).abs() < 1e-12, "F{j} y = {y}");
            // Consecutive footprints are one step length apart along x.
            assert!((x - steps.footprint(j - 1)[0] - 0.1).abs() < 1e-12);
        }
    }

    #[test]
    fn phases_split_each_step_by_the_single_support_fraction() {
        let steps = walk();
        assert_eq!(steps.phase(0.5), Phase::Startup);
        let close = |phase: Phase, step: usize, progress: f64, single: bool| match phase {
            Phase::Double { step: s, progress: p } => {
                !single && s == step && (p - progress).abs() < 1e-9
            }
            Phase::Single { step: s, progress: p } => {
                single && s == step && (p - progress).abs() < 1e-9
            }
            Phase::Startup => false,
        };
        // Double support lasts 25% of 0.6 s = 0.15 s, single support 0.45 s.
        assert!(close(steps.phase(1.0), 0, 0.0, false));
        assert!(close(steps.phase(1.075), 0, 0.5, false));
        assert!(close(steps.phase(1.15 + 0.225), 0, 0.5, true));
        assert!(close(steps.phase(1.0 + 3.0 * 0.6 + 0.3), 3, 1.0 / 3.0, true));
    }
}
