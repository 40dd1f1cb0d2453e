//! A push on the torso during a trial: a constant force over a time window
//! (MuJoCo's `xfrc_applied`), for balance tests.

use crate::trial::run_pushed;
use crate::workspace::Physics;
use crate::{Robot, TrialSettings};
use control::ControllerKind;
use features::{Context, TrialOutcome};

/// A force on the torso's origin from `start` for `duration` seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// s since the start of the trial.
    pub start: f64,
    /// s.
    pub duration: f64,
    /// World frame, N.
    pub force: [f64; 3],
}

impl Push {
    /// A push to the robot's left (+y) of `fraction` × its weight for
    /// `duration` s from `start`: an impulse of fraction × m·g × duration.
    pub fn lateral(robot: &Robot, fraction: f64, start: f64, duration: f64) -> Push {
        Push { start, duration, force: [0.0, fraction * robot.mass() * 9.81, 0.0] }
    }

    /// Sets the force on `body` for the physics step starting now.
    pub(crate) fn apply(&self, data: &mut Physics, body: usize) {
        let time = data.time();
        let on = time >= self.start && time < self.start + self.duration;
        let force = if on { self.force } else { [0.0; 3] };
        data.xfrc_applied_mut()[body][..3].copy_from_slice(&force);
    }
}

/// [`crate::run_trial`] with the torso pushed.
pub fn run_trial_pushed(
    robot: &Robot,
    controller: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    push: &Push,
) -> TrialOutcome {
    run_pushed(robot, controller, params, context, settings, Some(push), &mut |_| {})
}
