//! One walking trial: a robot, a controller with its parameters and a
//! context → a simulated forward walk → features and outcome.

use control::{ControllerKind, Observation};
use features::{
    ContactPoint, Context, Failure, FeatureAccumulator, PenaltyMode, Sample, TrialOutcome, catalog,
};
use mujoco_rs::mujoco_c::{mj_contactForce, mj_objectVelocity, mjtWarning};
use mujoco_rs::prelude::*;

use crate::actuation::{LowLevel, TorqueMeter};
use crate::dynamics::Probe;
use crate::push::Push;
use crate::record::Recorder;
use crate::robot::{GeomKind, Robot};
use crate::steady::{SteadyWatch, Stop};
use crate::workspace::{self, Physics};
use crate::{SimError, hooks};

/// A fall: torso below this fraction of its initial height…
pub const FALL_HEIGHT_FRACTION: f64 = 0.6;
/// …or torso axis more than this far from upright (against gravity), degrees.
pub const FALL_TILT_DEGREES: f64 = 60.0;
/// A contact point counts when its normal force exceeds this fraction of the
/// robot's weight (0.28 N on darwin): grazing touches have meaningless
/// friction ratios.
pub const CONTACT_THRESHOLD_WEIGHT_FRACTION: f64 = 0.01;
/// The longest trial, s: an hour of walking (a longer one is a typo that
/// would run for days).
pub const MAX_DURATION: f64 = 3600.0;

/// How a trial runs (configs and stores name its fields the same).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrialSettings {
    /// Length of the walk t_f, s.
    pub duration: f64,
    /// Controller period, s (a whole multiple of the physics timestep).
    pub control_period: f64,
    pub penalty: PenaltyMode,
    /// When a walk may end before `duration` (absent from stores = full).
    #[serde(default, skip_serializing_if = "Stop::is_full")]
    pub stop: Stop,
}

impl Default for TrialSettings {
    fn default() -> Self {
        TrialSettings {
            duration: 20.0,
            control_period: 0.008,
            penalty: PenaltyMode::TimeScaled,
            stop: Stop::Full,
        }
    }
}

/// What is wrong with a trial duration of `duration` s, if anything: the
/// one rule a trial's settings and an experiment config's share.
pub fn duration_problem(duration: f64) -> Option<String> {
    (!(duration > 0.0 && duration <= MAX_DURATION)).then(|| {
        format!("must be a positive number of seconds, at most {MAX_DURATION} (an hour of walking)")
    })
}

impl TrialSettings {
    /// Checks the settings against a robot's physics timestep.
    pub fn check(&self, robot: &Robot) -> Result<(), SimError> {
        let dt = robot.timestep();
        if let Some(problem) = duration_problem(self.duration) {
            return Err(SimError::Settings(format!(
                "duration = {} s: {problem}",
                features::number(self.duration)
            )));
        }
        if self.control_period > self.duration {
            return Err(SimError::Settings(format!(
                "control period = {} s must be at most the duration ({} s)",
                features::number(self.control_period),
                features::number(self.duration)
            )));
        }
        let ratio = self.control_period / dt;
        if !(ratio >= 1.0 && (ratio - ratio.round()).abs() < 1e-9) {
            return Err(SimError::Settings(format!(
                "control period = {} s must be a whole multiple of the physics timestep {dt} s",
                self.control_period
            )));
        }
        Ok(())
    }
}

/// Runs one trial. Physics trouble (falls, explosions, MuJoCo errors, panics)
/// ends as a failed outcome, never as an error of the caller.
pub fn run_trial(
    robot: &Robot,
    controller: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
) -> TrialOutcome {
    run_trial_recorded(robot, controller, params, context, settings, None)
}

/// [`run_trial`], writing the walk's time series to `recorder` if given.
pub fn run_trial_recorded(
    robot: &Robot,
    controller: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    recorder: Option<&mut Recorder>,
) -> TrialOutcome {
    match recorder {
        Some(recorder) => {
            run_observed(robot, controller, params, context, settings, &mut |frame| {
                recorder.row(frame)
            })
        }
        None => run_observed(robot, controller, params, context, settings, &mut |_| {}),
    }
}

/// The state of a trial at a control instant, after the new controls are set.
pub(crate) struct Frame<'a> {
    pub model: &'a MjModel,
    pub data: &'a Physics,
    pub robot: &'a Robot,
    pub feet: &'a [Vec<ContactPoint>; 2],
    pub contact_threshold: f64,
}

/// [`run_trial`], calling `observe` at every control instant.
pub(crate) fn run_observed(
    robot: &Robot,
    controller: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    observe: &mut dyn FnMut(&Frame),
) -> TrialOutcome {
    run_pushed(robot, controller, params, context, settings, None, observe)
}

/// [`run_observed`], with the torso pushed by `push`.
pub(crate) fn run_pushed(
    robot: &Robot,
    controller: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    push: Option<&Push>,
    observe: &mut dyn FnMut(&Frame),
) -> TrialOutcome {
    let names: Vec<&str> = catalog().iter().map(|f| f.name).collect();
    let error =
        |reason: String| TrialOutcome::error(reason, &names, settings.duration, settings.penalty);
    if let Err(e) = robot
        .check_controller(controller)
        .and(robot.check_context(context))
        .and(settings.check(robot))
    {
        return error(e.to_string());
    }
    // A generated robot (the manikin) has its own model per context.
    let robot = match robot.for_context(context) {
        Ok(robot) => robot,
        Err(e) => return error(e.to_string()),
    };
    let mut lease = workspace::lease(&robot, context);
    let outcome = hooks::catch_mujoco(|| {
        let data = lease.prepare();
        walk(&robot, data, controller, params, context, settings, push, observe)
    });
    match outcome {
        Ok(Ok(outcome)) => {
            lease.keep();
            outcome
        }
        // The controller cannot drive the robot's actuators (nothing ran).
        Ok(Err(reason)) => error(reason),
        // The workspace may be half-way through a step: the lease drops it.
        Err(reason) => error(reason),
    }
}

/// The walk, or why it cannot start.
#[allow(clippy::too_many_arguments)] // what a trial is, plus its workspace and hooks
fn walk(
    robot: &Robot,
    data: &mut Physics,
    kind: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    push: Option<&Push>,
    observe: &mut dyn FnMut(&Frame),
) -> Result<TrialOutcome, String> {
    data.qpos_mut().copy_from_slice(&robot.qpos0);
    data.ctrl_mut().copy_from_slice(&robot.hold);
    data.forward();

    let roles = kind.roles();
    // Optional roles the robot lacks have no joint: the controller sees 0
    // and its output is dropped.
    let joints: Vec<_> = roles.iter().map(|role| robot.roles.get(role)).collect();
    let driven: Vec<_> =
        joints.iter().enumerate().filter_map(|(k, joint)| joint.map(|j| (k, j))).collect();
    let mut controller = kind.build(params, settings.control_period, &robot.body);
    let mut angles = vec![0.0; roles.len()];
    let mut targets = vec![0.0; roles.len()];
    // Model-based controllers read the dynamics; every command goes
    // through the actuators' low-level layer.
    let mut probe = controller.uses_dynamics().then(|| Probe::new(data.model(), robot, &driven));
    let mut low_level = LowLevel::new(data.model(), robot, &joints, kind.command())?;
    let torque_meter = TorqueMeter::new(data.model());
    // The feed-forward's weight on each foot at the start (the controller's
    // first observation sees no foot force, as before any step).
    let first_support = match robot.feed_forward {
        true => contact_points(data, &robot.geoms, &mut [Vec::new(), Vec::new()]),
        false => [0.0; 2],
    };

    let dt = data.model().opt().timestep;
    let steps = (settings.duration / dt).round() as u64;
    let steps_per_control = (settings.control_period / dt).round() as u64;
    let gravity = data.model().opt().gravity;
    let up = gravity.map(|g| -g / gravity.iter().map(|x| x * x).sum::<f64>().sqrt());
    let weight = robot.mass() * context.get("mass_scale").unwrap_or(&1.0) * 9.81;
    let threshold = CONTACT_THRESHOLD_WEIGHT_FRACTION * weight;
    // Features measure forward positions along the ground (see `Ground`).
    let ground = robot.ground;
    let along = |[x, y, z]: [f64; 3]| [ground.forward(x), y, z];
    let start = along(data.xpos()[robot.torso]);
    let mut accumulator = FeatureAccumulator::new(dt, threshold, start);
    let mut feet: [Vec<ContactPoint>; 2] = [Vec::with_capacity(8), Vec::with_capacity(8)];
    let mut feet_along: [Vec<ContactPoint>; 2] = [Vec::new(), Vec::new()];
    let mut foot_force = [0.0; 2];
    let min_height = FALL_HEIGHT_FRACTION * robot.standing_height;
    let max_tilt_cos = FALL_TILT_DEGREES.to_radians().cos();
    let mut failure = None;
    let mut steady = match settings.stop {
        Stop::Full => None,
        Stop::Steady(steady) => Some((SteadyWatch::new(steady), steady.watch)),
    };
    let mut walked = settings.duration;

    for step in 0..steps {
        if step % steps_per_control == 0 {
            for &(k, joint) in &driven {
                angles[k] = joint.sign * (data.qpos()[joint.qpos] - joint.offset);
            }
            let dynamics = probe.as_mut().map(|probe| probe.update(data));
            let observation = Observation {
                time: data.time(),
                joint_angles: &angles,
                gyro: torso_gyro(data, robot.torso),
                torso_quat: data.xquat()[robot.torso],
                foot_force,
            };
            let period = if step == 0 { 0.0 } else { settings.control_period };
            match dynamics {
                Some(dynamics) => {
                    controller.step_dynamic(&observation, dynamics, period, &mut targets)
                }
                None => controller.step(&observation, period, &mut targets),
            }
            let support = if step == 0 { first_support } else { foot_force };
            low_level.update_feed_forward(data, support);
            low_level.command(&targets, data);
            observe(&Frame {
                model: data.model(),
                data,
                robot,
                feet: &feet,
                contact_threshold: threshold,
            });
        }

        low_level.apply(data);
        if let Some(push) = push {
            push.apply(data, robot.torso);
        }
        data.step();
        let time = data.time();
        if let Some(reason) = instability(data) {
            failure = Some((Failure::Explosion, time, reason));
            break;
        }

        foot_force = contact_points(data, &robot.geoms, &mut feet);
        let torso = along(data.xpos()[robot.torso]);
        let intended = match controller.intended_position(time) {
            Some([x, y]) => [start[0] + x, start[1] + y],
            None => [torso[0], start[1]],
        };
        let torque_sq = torque_meter.squared(data);
        let soles =
            [0, 1].map(|side| sole_outline(data, robot, side).map(|[x, y]| [ground.forward(x), y]));
        let sample_feet = ground.contacts(&feet, &mut feet_along);
        accumulator.push(&Sample { time, torso, intended, torque_sq, feet: sample_feet, soles });

        let mat = data.xmat()[robot.torso];
        let tilt_cos = mat[2] * up[0] + mat[5] * up[1] + mat[8] * up[2];
        let height = ground.height(data.xpos()[robot.torso]);
        if height < min_height || tilt_cos < max_tilt_cos {
            let what = if height < min_height {
                "torso below its fall height"
            } else {
                "torso tilted past the fall limit"
            };
            failure = Some((Failure::Fall, time, format!("{what} at t = {time:.3} s")));
            break;
        }
        if let Some((watch, features)) = &mut steady {
            let touching = foot_force[0] > threshold;
            let means = || {
                let values = accumulator.features();
                features.names().map(|name| values[name]).collect()
            };
            if watch.step(time, touching, ground.on_incline(torso[0]), means) {
                walked = time;
                break;
            }
        }
    }
    // A steady stop walked less than asked: its duration says how long.
    Ok(TrialOutcome::new(accumulator.features(), failure, walked, settings.penalty))
}

/// The reason the simulation is unstable, if it is.
fn instability(data: &Physics) -> Option<String> {
    let warnings = data.warning();
    for (kind, what) in [
        (mjtWarning::mjWARN_BADQACC, "bad acceleration"),
        (mjtWarning::mjWARN_BADQVEL, "bad velocity"),
        (mjtWarning::mjWARN_BADQPOS, "bad position"),
    ] {
        if warnings[kind as usize].number > 0 {
            return Some(format!("MuJoCo detected a {what} (warning {kind:?})"));
        }
    }
    let finite = data.qpos().iter().chain(data.qvel()).all(|x| x.is_finite());
    (!finite).then(|| "non-finite state".to_string())
}

/// Collects each foot's floor contacts (position, normal and tangential
/// force) and returns the summed normal force per foot.
fn contact_points(
    data: &Physics,
    geoms: &[GeomKind],
    feet: &mut [Vec<ContactPoint>; 2],
) -> [f64; 2] {
    feet.iter_mut().for_each(Vec::clear);
    let mut force = [0.0; 2];
    for (i, contact) in data.contact().iter().enumerate() {
        let kinds = [geoms[contact.geom[0] as usize], geoms[contact.geom[1] as usize]];
        let side = match kinds {
            [GeomKind::Foot(side), GeomKind::Floor] | [GeomKind::Floor, GeomKind::Foot(side)] => {
                side
            }
            _ => continue,
        };
        let mut wrench = [0.0f64; 6];
        // SAFETY: `i` < ncon, and the buffer holds the 6 numbers written.
        unsafe { mj_contactForce(data.model().ffi(), data.ffi(), i as i32, &mut wrench) };
        let normal = wrench[0].abs();
        let point = ContactPoint {
            position: [contact.pos[0], contact.pos[1]],
            normal,
            tangential: wrench[1].hypot(wrench[2]),
        };
        force[side] += normal;
        feet[side].push(point);
    }
    force
}

/// A foot's sole corners in the ground plane.
pub(crate) fn sole_outline(data: &Physics, robot: &Robot, side: usize) -> [[f64; 2]; 4] {
    let foot = &robot.feet[side];
    let (pos, mat) = (data.xpos()[foot.body], data.xmat()[foot.body]);
    foot.sole.outline.map(|c| {
        std::array::from_fn(|r| {
            pos[r] + mat[3 * r] * c[0] + mat[3 * r + 1] * c[1] + mat[3 * r + 2] * c[2]
        })
    })
}

/// The torso's angular velocity in its own frame, rad/s.
fn torso_gyro(data: &Physics, torso: usize) -> [f64; 3] {
    let mut velocity = [0.0f64; 6];
    // SAFETY: `torso` is a valid body id and the buffer holds 6 numbers.
    unsafe {
        mj_objectVelocity(
            data.model().ffi(),
            data.ffi(),
            MjtObjBase::mjOBJ_BODY as i32,
            torso as i32,
            &mut velocity,
            1,
        )
    };
    [velocity[0], velocity[1], velocity[2]]
}
