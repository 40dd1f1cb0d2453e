//! The ZMP reference: while standing, moving smoothly from where it starts
//! (below the CoM at rest) to the midpoint of the feet; on the stance
//! foot's sole centre in single support; moving linearly from the previous
//! support to the next one in double support.

use super::footsteps::{Footsteps, Phase};
use super::smoothstep;

/// The reference ZMP (x, y) at `time`, for a walk whose ZMP is at `start`
/// at t = 0.
pub(crate) fn zmp_reference(steps: &Footsteps, start: [f64; 2], time: f64) -> [f64; 2] {
    match steps.phase(time) {
        Phase::Startup => {
            // A step from the start to the feet would jolt the robot; the
            // smooth shift (zero slope at both ends) lets the CoM follow.
            let shift = smoothstep(time / steps.startup());
            let middle = steps.start_midpoint();
            [start[0] + (middle[0] - start[0]) * shift, start[1] + (middle[1] - start[1]) * shift]
        }
        Phase::Double { step, progress } => {
            // The first step starts from both feet; later ones from the
            // foot that was the stance foot of the step before.
            let from = if step == 0 { steps.start_midpoint() } else { steps.footprint(step) };
            let to = steps.footprint(step + 1);
            [from[0] + (to[0] - from[0]) * progress, from[1] + (to[1] - from[1]) * progress]
        }
        Phase::Single { step, .. } => steps.footprint(step + 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zmp::footsteps::Gait;

    #[test]
    fn sits_on_the_stance_foot_and_moves_between_feet() {
        let gait = Gait {
            step_length: 0.1,
            step_width: 0.1,
            step_duration: 1.0,
            single_support: 0.8,
            startup: 1.0,
        };
        let steps = Footsteps::new(gait, [[0.0, 0.05], [0.0, -0.05]]);
        // Standing: from the start (here 2 cm behind the feet) to their
        // midpoint, half-way at half the startup time.
        assert_eq!(zmp_reference(&steps, [-0.02, 0.0], 0.0), [-0.02, 0.0]);
        assert!((zmp_reference(&steps, [-0.02, 0.0], 0.5)[0] + 0.01).abs() < 1e-12);
        assert!(zmp_reference(&steps, [-0.02, 0.0], 0.999999999)[0].abs() < 1e-9);
        let zmp_reference = |steps: &Footsteps, t: f64| zmp_reference(steps, [-0.02, 0.0], t);
        // Step 0: double support 1.0–1.2 s towards the left foot F₁.
        let halfway = zmp_reference(&steps, 1.1);
        assert!((halfway[1] - 0.025).abs() < 1e-12 && halfway[0].abs() < 1e-12, "{halfway:?}");
        assert_eq!(zmp_reference(&steps, 1.5), [0.0, 0.05]);
        // Step 1: from F₁ to F₂ (right foot, one step ahead), then on F₂.
        let moving = zmp_reference(&steps, 2.1);
        assert!((moving[0] - 0.05).abs() < 1e-12 && moving[1].abs() < 1e-12, "{moving:?}");
        assert_eq!(zmp_reference(&steps, 2.5), steps.footprint(2));
        assert_eq!(steps.footprint(2), [0.1, -0.05]);
    }
}
