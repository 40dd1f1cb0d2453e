//! One walking trial: a robot, a controller with its parameters and a
//! context → a simulated forward walk → features and outcome.

use control::{ControllerKind, Observation};
use features::{
    ContactPoint, Context, Failure, FeatureAccumulator, PenaltyMode, Sample, TrialOutcome, catalog,
};
use mujoco_rs::mujoco_c::{mj_contactForce, mj_objectVelocity, mjtWarning};
use mujoco_rs::prelude::*;

use crate::record::Recorder;
use crate::robot::{GeomKind, Robot};
use crate::{SimError, context, hooks};

/// A fall: torso below this fraction of its initial height…
pub const FALL_HEIGHT_FRACTION: f64 = 0.6;
/// …or torso axis more than this far from upright (against gravity), degrees.
pub const FALL_TILT_DEGREES: f64 = 60.0;
/// A contact point counts when its normal force exceeds this fraction of the
/// robot's weight (0.28 N on darwin): grazing touches have meaningless
/// friction ratios.
pub const CONTACT_THRESHOLD_WEIGHT_FRACTION: f64 = 0.01;

/// How a trial runs.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSettings {
    /// Length of the walk t_f, s.
    pub duration: f64,
    /// Controller period, s (a whole multiple of the physics timestep).
    pub control_period: f64,
    pub penalty: PenaltyMode,
}

impl Default for TrialSettings {
    fn default() -> Self {
        TrialSettings { duration: 20.0, control_period: 0.008, penalty: PenaltyMode::TimeScaled }
    }
}

impl TrialSettings {
    /// Checks the settings against a robot's physics timestep.
    pub fn check(&self, robot: &Robot) -> Result<(), SimError> {
        let dt = robot.timestep();
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return Err(SimError::Settings(format!(
                "duration = {} s must be a positive number",
                self.duration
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
    pub data: &'a MjData<&'a MjModel>,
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
    hooks::catch_mujoco(|| walk(&robot, controller, params, context, settings, observe))
        .unwrap_or_else(error)
}

fn walk(
    robot: &Robot,
    kind: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    observe: &mut dyn FnMut(&Frame),
) -> TrialOutcome {
    let mut model = robot.model.clone();
    let masses_changed = context::apply(&mut model, &robot.geoms, context);
    if masses_changed {
        // Inertial constants (e.g. the solver's body weights) follow the masses.
        MjData::new(&mut model).set_const();
    }
    let mut data = MjData::new(&model);
    data.qpos_mut().copy_from_slice(&robot.qpos0);
    data.ctrl_mut().copy_from_slice(&robot.hold);
    data.forward();

    let roles = kind.roles();
    let joints: Vec<_> = roles.iter().map(|role| &robot.roles[role]).collect();
    let mut controller = kind.build(params, settings.control_period, &robot.body);
    let mut angles = vec![0.0; roles.len()];
    let mut targets = vec![0.0; roles.len()];

    let dt = model.opt().timestep;
    let steps = (settings.duration / dt).round() as u64;
    let steps_per_control = (settings.control_period / dt).round() as u64;
    let gravity = model.opt().gravity;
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

    for step in 0..steps {
        if step % steps_per_control == 0 {
            for (angle, joint) in angles.iter_mut().zip(&joints) {
                *angle = joint.sign * (data.qpos()[joint.qpos] - joint.offset);
            }
            let observation = Observation {
                time: data.time(),
                joint_angles: &angles,
                gyro: torso_gyro(&model, &data, robot.torso),
                torso_quat: data.xquat()[robot.torso],
                foot_force,
            };
            let period = if step == 0 { 0.0 } else { settings.control_period };
            controller.step(&observation, period, &mut targets);
            for (target, joint) in targets.iter().zip(&joints) {
                let mut ctrl = joint.offset + joint.sign * target;
                if let Some([low, high]) = joint.range {
                    ctrl = ctrl.clamp(low, high);
                }
                data.ctrl_mut()[joint.actuator] = ctrl;
            }
            observe(&Frame {
                model: &model,
                data: &data,
                robot,
                feet: &feet,
                contact_threshold: threshold,
            });
        }

        data.step();
        let time = data.time();
        if let Some(reason) = instability(&data) {
            failure = Some((Failure::Explosion, time, reason));
            break;
        }

        foot_force = contact_points(&model, &data, &robot.geoms, &mut feet);
        let torso = along(data.xpos()[robot.torso]);
        let intended = match controller.intended_position(time) {
            Some([x, y]) => [start[0] + x, start[1] + y],
            None => [torso[0], start[1]],
        };
        let torque_sq = data.actuator_force().iter().map(|f| f * f).sum();
        let soles = [0, 1]
            .map(|side| sole_outline(&data, robot, side).map(|[x, y]| [ground.forward(x), y]));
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
    }
    TrialOutcome::new(accumulator.features(), failure, settings.duration, settings.penalty)
}

/// The reason the simulation is unstable, if it is.
fn instability(data: &MjData<&MjModel>) -> Option<String> {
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
    model: &MjModel,
    data: &MjData<&MjModel>,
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
        unsafe { mj_contactForce(model.ffi(), data.ffi(), i as i32, &mut wrench) };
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
pub(crate) fn sole_outline(data: &MjData<&MjModel>, robot: &Robot, side: usize) -> [[f64; 2]; 4] {
    let foot = &robot.feet[side];
    let (pos, mat) = (data.xpos()[foot.body], data.xmat()[foot.body]);
    foot.sole.map(|c| {
        std::array::from_fn(|r| {
            pos[r] + mat[3 * r] * c[0] + mat[3 * r + 1] * c[1] + mat[3 * r + 2] * c[2]
        })
    })
}

/// The torso's angular velocity in its own frame, rad/s.
fn torso_gyro(model: &MjModel, data: &MjData<&MjModel>, torso: usize) -> [f64; 3] {
    let mut velocity = [0.0f64; 6];
    // SAFETY: `torso` is a valid body id and the buffer holds 6 numbers.
    unsafe {
        mj_objectVelocity(
            model.ffi(),
            data.ffi(),
            MjtObjBase::mjOBJ_BODY as i32,
            torso as i32,
            &mut velocity,
            1,
        )
    };
    [velocity[0], velocity[1], velocity[2]]
}
