//! What a trial costs beyond MuJoCo's own stepping: a whole `run_trial`
//! (set-up, controller, features, checks) against a bare `mj_step` loop that
//! replays the controls the controller produced, so both simulate exactly
//! the same walk. Times are the thread's CPU time, not wall time: on a
//! machine shared with other work, wall time mostly measures the others.

use control::ControllerKind;
use features::Context;

use crate::trial::{run_observed, run_trial};
use crate::workspace;
use crate::{Robot, TrialSettings};

/// CPU times of one trial and of bare stepping through the same walk.
#[derive(Debug, Clone, Copy)]
pub struct TrialCost {
    /// Simulated seconds of the walk (up to a fall).
    pub simulated: f64,
    /// CPU seconds of the whole trial, best of the repeats.
    pub trial: f64,
    /// CPU seconds of bare `mj_step` through the same walk, best of the
    /// repeats.
    pub bare: f64,
}

impl TrialCost {
    /// Simulated seconds per CPU second of bare stepping.
    pub fn bare_rate(&self) -> f64 {
        self.simulated / self.bare
    }

    /// Simulated seconds per CPU second of the trial.
    pub fn trial_rate(&self) -> f64 {
        self.simulated / self.trial
    }

    /// What the trial costs beyond bare stepping, ms.
    pub fn overhead_ms(&self) -> f64 {
        (self.trial - self.bare) * 1e3
    }

    /// [`TrialCost::overhead_ms`] as a percentage of the bare stepping.
    pub fn overhead_percent(&self) -> f64 {
        (self.trial / self.bare - 1.0) * 100.0
    }
}

/// Times `run_trial` and a bare `mj_step` loop replaying its controls, best
/// of `repeats` each, after an untimed trial that records the controls and
/// the state at each control instant, and an untimed bare loop that checks
/// it goes through the very same states.
pub fn trial_cost(
    robot: &Robot,
    kind: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    repeats: usize,
) -> TrialCost {
    // The controls and the state at every control instant.
    let mut controls = Vec::new();
    let mut states = Vec::new();
    let outcome = run_observed(robot, kind, params, context, settings, &mut |frame| {
        controls.push(frame.data.ctrl().to_vec());
        states.push(frame.data.qpos().to_vec());
    });
    let simulated = outcome.fall_time.unwrap_or(outcome.duration);

    // Bare stepping on the workspace the trials use (same model memory).
    let variant = robot.for_context(context).expect("the trial ran in this context");
    let steps_per_control = (settings.control_period / variant.timestep()).round() as usize;
    let steps = (simulated / variant.timestep()).round() as usize;
    let bare_walk = |check: bool| {
        let mut lease = workspace::lease(&variant, context);
        let data = lease.prepare();
        data.qpos_mut().copy_from_slice(&variant.qpos0);
        data.ctrl_mut().copy_from_slice(&variant.hold);
        data.forward();
        let start = thread_seconds();
        for step in 0..steps {
            if step % steps_per_control == 0 {
                let instant = step / steps_per_control;
                if check {
                    assert!(
                        data.qpos() == states[instant],
                        "bare stepping left the walk at {step}"
                    );
                }
                data.ctrl_mut().copy_from_slice(&controls[instant]);
            }
            data.step();
        }
        let seconds = thread_seconds() - start;
        lease.keep();
        seconds
    };
    bare_walk(true);
    // Alternated, so that both see the same load on a shared machine.
    let (mut trial, mut bare) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..repeats {
        let start = thread_seconds();
        std::hint::black_box(run_trial(robot, kind, params, context, settings));
        trial = trial.min(thread_seconds() - start);
        bare = bare.min(bare_walk(false));
    }
    TrialCost { simulated, trial, bare }
}

/// CPU time of the calling thread, s.
fn thread_seconds() -> f64 {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `now` is a valid timespec to write; the clock exists on Linux.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    now.tv_sec as f64 + now.tv_nsec as f64 * 1e-9
}
