//! Replay recording: a trial run as usual that also keeps what is needed to
//! draw the walk again — the model's visible geoms (shape, size, pose on
//! their body, colour) and every drawn body's world pose per frame. Reports
//! turn it into an interactive 3D replay; nothing here draws.

use control::ControllerKind;
use features::{Context, ReplayGeom, ReplayShape, TrialOutcome};
use mujoco_rs::prelude::*;

use crate::robot::Robot;
use crate::trial::{Frame, TrialSettings, run_observed};

#[derive(Debug, Clone, PartialEq)]
pub struct ReplayRecording {
    /// Names of the recorded bodies (those with a drawn geom, and the torso).
    pub bodies: Vec<String>,
    /// Index of the torso in `bodies`.
    pub torso: usize,
    pub geoms: Vec<ReplayGeom>,
    /// The trial's gravity (m/s²), rotated on ramps.
    pub gravity: [f64; 3],
    /// Time of each frame, s.
    pub times: Vec<f64>,
    /// Per frame, per body: world position then quaternion (w, x, y, z).
    pub poses: Vec<Vec<[f64; 7]>>,
}

/// MuJoCo's viewer shows geom groups 0–2 by default; models put collision
/// duplicates of their visual meshes in group 3, so those stay hidden.
const VISIBLE_GROUPS: i32 = 3;

/// Runs the trial and records a frame every `frame_period` seconds (at the
/// first control instant at or after each multiple; 0 records every one).
/// The recording is `None` when the trial never started (bad settings, a
/// MuJoCo error before the first step): the outcome says why.
pub fn run_trial_replay(
    robot: &Robot,
    controller: &dyn ControllerKind,
    params: &[f64],
    context: &Context,
    settings: &TrialSettings,
    frame_period: f64,
) -> (TrialOutcome, Option<ReplayRecording>) {
    let mut recording: Option<ReplayRecording> = None;
    // The model's body id of each recorded body; set with the first frame.
    let mut body_ids: Vec<usize> = Vec::new();
    let mut next_time = 0.0;
    let outcome =
        run_observed(robot, controller, params, context, settings, &mut |frame: &Frame| {
            let recording = recording.get_or_insert_with(|| {
                let (described, ids) = describe(frame);
                body_ids = ids;
                described
            });
            let time = frame.data.time();
            if time + 1e-9 < next_time {
                return;
            }
            next_time += frame_period;
            let (xpos, xquat) = (frame.data.xpos(), frame.data.xquat());
            recording.times.push(time);
            recording.poses.push(
                body_ids
                    .iter()
                    .map(|&b| {
                        [
                            xpos[b][0],
                            xpos[b][1],
                            xpos[b][2],
                            xquat[b][0],
                            xquat[b][1],
                            xquat[b][2],
                            xquat[b][3],
                        ]
                    })
                    .collect(),
            );
        });
    (outcome, recording)
}

/// The static part of a recording, from the trial's own (context-edited)
/// model: the drawn geoms and which bodies carry them.
fn describe(frame: &Frame) -> (ReplayRecording, Vec<usize>) {
    let model = frame.model;
    let nbody = model.ffi().nbody as usize;
    let (types, bodies_of, groups) = (model.geom_type(), model.geom_bodyid(), model.geom_group());
    let shape_of = |g: usize| match types[g] {
        MjtGeomBase::mjGEOM_PLANE => Some(ReplayShape::Plane),
        MjtGeomBase::mjGEOM_SPHERE => Some(ReplayShape::Sphere),
        MjtGeomBase::mjGEOM_CAPSULE => Some(ReplayShape::Capsule),
        MjtGeomBase::mjGEOM_ELLIPSOID => Some(ReplayShape::Ellipsoid),
        MjtGeomBase::mjGEOM_CYLINDER => Some(ReplayShape::Cylinder),
        MjtGeomBase::mjGEOM_BOX | MjtGeomBase::mjGEOM_MESH => Some(ReplayShape::Box),
        // Height fields and SDFs: no simple shape to draw.
        _ => None,
    };
    let drawn: Vec<(usize, ReplayShape)> = (0..model.ffi().ngeom as usize)
        .filter(|&g| groups[g] < VISIBLE_GROUPS)
        .filter_map(|g| Some((g, shape_of(g)?)))
        .collect();

    let mut body_index = vec![None; nbody];
    let mut body_ids = Vec::new();
    let torso = frame.robot.torso;
    for b in drawn.iter().map(|&(g, _)| bodies_of[g] as usize).chain([torso]) {
        if b != 0 && body_index[b].is_none() {
            body_index[b] = Some(body_ids.len());
            body_ids.push(b);
        }
    }
    let geoms = drawn
        .iter()
        .map(|&(g, shape)| {
            let (mut size, mut pos, quat) =
                (model.geom_size()[g], model.geom_pos()[g], model.geom_quat()[g]);
            if types[g] == MjtGeomBase::mjGEOM_MESH {
                // The bounding box, (centre, half-sizes) in the geom's frame.
                let aabb = model.geom_aabb()[g];
                let centre = rotate(quat, [aabb[0], aabb[1], aabb[2]]);
                pos = std::array::from_fn(|i| pos[i] + centre[i]);
                size = [aabb[3], aabb[4], aabb[5]];
            }
            let material = model.geom_matid()[g];
            let rgba = if material >= 0 {
                model.mat_rgba()[material as usize]
            } else {
                model.geom_rgba()[g]
            };
            ReplayGeom { body: body_index[bodies_of[g] as usize], shape, size, pos, quat, rgba }
        })
        .collect();
    let bodies = body_ids
        .iter()
        .map(|&b| {
            model
                .id_to_name(MjtObjBase::mjOBJ_BODY, b)
                .map_or_else(|| format!("body{b}"), str::to_string)
        })
        .collect();
    let recording = ReplayRecording {
        bodies,
        torso: body_index[torso].expect("the torso is recorded"),
        geoms,
        gravity: model.opt().gravity,
        times: Vec::new(),
        poses: Vec::new(),
    };
    (recording, body_ids)
}

/// `v` rotated by the unit quaternion `q` (w, x, y, z).
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = q;
    let u = [x, y, z];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    std::array::from_fn(|i| v[i] + w * t[i] + ut[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_rotation() {
        let half = std::f64::consts::FRAC_1_SQRT_2;
        // 90° about z takes x to y.
        let r = rotate([half, 0.0, 0.0, half], [1.0, 0.0, 0.0]);
        assert!((r[0]).abs() < 1e-12 && (r[1] - 1.0).abs() < 1e-12 && r[2].abs() < 1e-12, "{r:?}");
        assert_eq!(rotate([1.0, 0.0, 0.0, 0.0], [0.3, -0.2, 0.1]), [0.3, -0.2, 0.1]);
    }

    fn darwin_walk(context: &Context) -> (TrialOutcome, ReplayRecording) {
        let robot = Robot::load("darwin", None).unwrap();
        let cpg = control::controller("cpg").unwrap();
        let (_, values) =
            control::parse_param_file(include_str!("../../../params/cpg-darwin-default.toml"))
                .unwrap();
        let params = control::resolve_params(cpg.params(), &values).unwrap();
        let settings = TrialSettings { duration: 1.0, ..TrialSettings::default() };
        let (outcome, recording) =
            run_trial_replay(&robot, cpg, &params, context, &settings, 0.032);
        // Recording changes nothing about the trial.
        assert_eq!(outcome, crate::run_trial(&robot, cpg, &params, context, &settings));
        (outcome, recording.expect("the walk started"))
    }

    #[test]
    fn a_recorded_walk_has_the_visible_geoms_and_every_body_pose_per_frame() {
        let (_, replay) = darwin_walk(&Context::new());
        // 1 s at one frame per 32 ms (every 4th 8-ms control instant).
        assert_eq!(replay.times.len(), 32);
        assert!((replay.times[1] - 0.032).abs() < 1e-9, "{:?}", &replay.times[..3]);
        assert!(replay.poses.iter().all(|frame| frame.len() == replay.bodies.len()));
        assert_eq!(replay.bodies[replay.torso], "torso");
        let floor: Vec<_> = replay.geoms.iter().filter(|g| g.shape == ReplayShape::Plane).collect();
        assert_eq!(floor.len(), 1);
        assert_eq!(floor[0].body, None);
        assert!(
            replay.geoms.iter().filter(|g| g.shape == ReplayShape::Capsule).count() >= 8,
            "limbs"
        );
        // The torso box has its material's colour, not MuJoCo's default grey.
        let torso_box = replay
            .geoms
            .iter()
            .find(|g| g.body == Some(replay.torso) && g.shape == ReplayShape::Box)
            .unwrap();
        assert_eq!(torso_box.rgba, [0.85, 0.85, 0.88, 1.0]);
        // Poses are world poses: the torso starts at its stand height, upright.
        let start = replay.poses[0][replay.torso];
        assert!(start[2] > 0.25 && start[2] < 0.4, "{start:?}");
        assert!((start[3].abs() - 1.0).abs() < 0.05, "{start:?}");
        assert_eq!(replay.gravity, [0.0, 0.0, -9.81]);
    }

    #[test]
    fn a_ramp_is_recorded_as_rotated_gravity() {
        let mut ramp = Context::new();
        ramp.insert("slope".into(), 6.0);
        let (_, replay) = darwin_walk(&ramp);
        let g = replay.gravity;
        assert!(g[0] < -0.5 && g[2] < -9.0, "{g:?}");
    }
}
