//! A robot: a compiled MuJoCo model plus what the trial needs to know about
//! it (which joint plays which role, the feet, the torso, the floor, the
//! initial pose), resolved once so every trial only copies the model.

use std::collections::BTreeMap;
use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use control::{Body, ControllerKind, Leg, Role};
use features::Context;
use mujoco_rs::mujoco_c::{mjtJoint, mjtTrn};
use mujoco_rs::prelude::*;

use crate::joint_map::JointMap;
use crate::manikin;
use crate::ramp::{self, Ground};
use crate::variants::{Mjcf, Source, Variants};
use crate::{SimError, context, hooks};

/// A built-in robot: its name, MJCF and joint map, embedded in the binary.
struct BuiltIn {
    name: &'static str,
    mjcf: &'static str,
    joint_map: &'static str,
}

const BUILT_IN: &[BuiltIn] = &[
    BuiltIn {
        name: "darwin",
        mjcf: include_str!("../../../models/darwin.xml"),
        joint_map: include_str!("../../../models/darwin.joints.toml"),
    },
    BuiltIn {
        name: "icub",
        mjcf: include_str!("../../../models/icub.xml"),
        joint_map: include_str!("../../../models/icub.joints.toml"),
    },
];

/// Names of the built-in robots: those with a fixed MJCF, then the
/// generated `manikin`.
pub fn robot_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|b| b.name).chain([manikin::NAME]).collect()
}

/// How a controller role reaches the model.
#[derive(Debug, Clone)]
pub(crate) struct RoleJoint {
    pub qpos: usize,
    pub actuator: usize,
    pub sign: f64,
    pub offset: f64,
    /// Joint limits (model angles), when the joint is limited.
    pub range: Option<[f64; 2]>,
}

/// What a geom is to the trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum GeomKind {
    Other,
    Floor,
    Foot(usize),
}

#[derive(Debug, Clone)]
pub(crate) struct Foot {
    pub body: usize,
    /// Sole corners in the foot body's frame.
    pub sole: [[f64; 3]; 4],
}

/// A loaded robot, shared read-only by all trials (and threads).
pub struct Robot {
    pub(crate) name: String,
    pub(crate) model: MjModel,
    pub(crate) roles: BTreeMap<Role, RoleJoint>,
    pub(crate) geoms: Vec<GeomKind>,
    pub(crate) feet: [Foot; 2],
    pub(crate) torso: usize,
    /// Initial generalized positions (keyframe `stand`, else the first
    /// keyframe, else the model's default pose).
    pub(crate) qpos0: Vec<f64>,
    /// Control of every actuator that holds the initial pose.
    pub(crate) hold: Vec<f64>,
    /// Torso height at the initial pose, m.
    pub(crate) standing_height: f64,
    /// What controllers may know of the body.
    pub(crate) body: Body,
    /// For a robot whose model depends on the context (the manikin): the
    /// models compiled per size. `None` for a fixed model.
    variants: Option<Variants<[u64; 2]>>,
    /// The MJCF and joint map it was built from, for its variants.
    pub(crate) source: Source,
    /// This robot with a ramp, per angle (bits).
    ramps: Variants<u64>,
    /// What the trial measures positions against.
    pub(crate) ground: Ground,
}

/// The robot a trial in some context runs on: the loaded robot itself, or
/// the variant generated for the context (see [`Robot::for_context`]).
pub enum ContextRobot<'a> {
    Fixed(&'a Robot),
    Generated(Arc<Robot>),
}

impl Deref for ContextRobot<'_> {
    type Target = Robot;

    fn deref(&self) -> &Robot {
        match self {
            ContextRobot::Fixed(robot) => robot,
            ContextRobot::Generated(robot) => robot,
        }
    }
}

impl Robot {
    /// Loads a robot: a built-in name (optionally with another joint map), an
    /// MJCF file with its joint map, or a joint-map file whose `model` field
    /// names the MJCF (relative to the joint map).
    ///
    /// `manikin` is generated (see [`crate::manikin`]): the loaded robot has
    /// the default size, and [`Robot::for_context`] gives the one of a
    /// context's `height` and `mass`.
    pub fn load(robot: &str, joint_map: Option<&Path>) -> Result<Robot, SimError> {
        if robot == manikin::NAME {
            if let Some(path) = joint_map {
                return Err(SimError::JointMap {
                    path: path.display().to_string(),
                    message: "robot `manikin` generates its own joint map; it takes no --joint-map"
                        .into(),
                });
            }
            let mut base = manikin::build(manikin::Size::of(&Context::new()))?;
            base.variants = Some(Variants::default());
            return Ok(base);
        }
        if let Some(built_in) = BUILT_IN.iter().find(|b| b.name == robot) {
            let (map_text, map_name) = match joint_map {
                Some(path) => (read(path)?, path.display().to_string()),
                None => (built_in.joint_map.to_string(), format!("(built-in {robot}.joints.toml)")),
            };
            let model = MjModel::from_xml_string(built_in.mjcf).map_err(|e| SimError::Model {
                model: robot.to_string(),
                message: e.to_string(),
            })?;
            let mjcf = Mjcf::Text(built_in.mjcf.into());
            return Robot::bind_text(robot.to_string(), model, mjcf, &map_text, &map_name);
        }
        let path = PathBuf::from(robot);
        let is_file =
            |p: &Path| p.extension().is_some_and(|e| e == "xml" || e == "toml") || p.exists();
        if !is_file(&path) {
            return Err(SimError::UnknownRobot {
                name: robot.to_string(),
                allowed: robot_names().join(", "),
            });
        }
        let (mjcf, map_path) = if path.extension().is_some_and(|e| e == "toml") {
            let text = read(&path)?;
            let model = JointMap::parse(&text)
                .map_err(|message| SimError::JointMap { path: robot.to_string(), message })?
                .0
                .model
                .ok_or_else(|| SimError::JointMap {
                    path: robot.to_string(),
                    message: "has no `model = \"FILE.xml\"` naming the MJCF file".into(),
                })?;
            (path.parent().unwrap_or(Path::new(".")).join(model), path.clone())
        } else {
            (
                path.clone(),
                joint_map.ok_or_else(|| SimError::MissingJointMap(path.clone()))?.to_path_buf(),
            )
        };
        if !mjcf.is_file() {
            return Err(SimError::Read { path: mjcf, source: std::io::ErrorKind::NotFound.into() });
        }
        let map_text = read(&map_path)?;
        let model = MjModel::from_xml(&mjcf).map_err(|e| SimError::Model {
            model: mjcf.display().to_string(),
            message: e.to_string(),
        })?;
        let map_name = map_path.display().to_string();
        Robot::bind_text(robot.to_string(), model, Mjcf::File(mjcf), &map_text, &map_name)
    }

    /// The robot's name (built-in name or MJCF path).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.model.body_mass().iter().sum()
    }

    /// Torso height at the initial pose, m.
    pub fn standing_height(&self) -> f64 {
        self.standing_height
    }

    /// The physics timestep, s.
    pub fn timestep(&self) -> f64 {
        self.model.opt().timestep
    }

    /// What controllers are told about the body.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// Checks that the joint map gives every role `controller` drives.
    pub fn check_controller(&self, controller: &dyn ControllerKind) -> Result<(), SimError> {
        match controller.roles().iter().find(|role| !self.roles.contains_key(role)) {
            Some(role) => Err(SimError::MissingRole {
                controller: controller.name().to_string(),
                robot: self.name.clone(),
                role: role.name(),
            }),
            None => Ok(()),
        }
    }

    /// Checks every context variable: known, in range, and meant for this
    /// robot (`height` and `mass` choose the manikin's size, so they are
    /// refused on robots with a fixed model).
    pub fn check_context(&self, context: &Context) -> Result<(), SimError> {
        context::check_context(context)?;
        if self.variants.is_none()
            && let Some(name) =
                context.keys().find(|name| manikin::VARIABLES.contains(&name.as_str()))
        {
            return Err(SimError::ContextNotForRobot {
                name: name.clone(),
                robot: self.name.clone(),
                only: manikin::NAME,
            });
        }
        Ok(())
    }

    /// The robot that trials in `context` run on: this one, or the variant
    /// the context chooses (compiled on first use, then shared by every
    /// thread): for the manikin the model of the context's height and mass,
    /// and with a `ramp` that model with the ramp in front of it.
    pub fn for_context(&self, context: &Context) -> Result<ContextRobot<'_>, SimError> {
        let sized = match &self.variants {
            None => ContextRobot::Fixed(self),
            Some(variants) => {
                let size = manikin::Size::of(context);
                ContextRobot::Generated(variants.get(size.key(), || manikin::build(size))?)
            }
        };
        match ramp::angle(context) {
            None => Ok(sized),
            Some(degrees) => Ok(ContextRobot::Generated(
                sized.ramps.get(degrees.to_bits(), || ramp::build(&sized, degrees))?,
            )),
        }
    }

    /// [`Robot::resolve`] of a joint-map file's text.
    fn bind_text(
        name: String,
        model: MjModel,
        mjcf: Mjcf,
        map_text: &str,
        map_name: &str,
    ) -> Result<Robot, SimError> {
        let map = JointMap::parse(map_text)
            .map_err(|message| SimError::JointMap { path: map_name.to_string(), message })?;
        Robot::bind(name, model, Source { mjcf, map, map_name: map_name.to_string() })
    }

    /// [`Robot::resolve`], with MuJoCo errors (e.g. an arena too small for
    /// `mjData`) reported as model errors.
    pub(crate) fn bind(name: String, model: MjModel, source: Source) -> Result<Robot, SimError> {
        let model_name = name.clone();
        hooks::catch_mujoco(|| Robot::resolve(name, model, source))
            .unwrap_or_else(|message| Err(SimError::Model { model: model_name, message }))
    }

    fn resolve(name: String, mut model: MjModel, source: Source) -> Result<Robot, SimError> {
        let (map, role_entries) = &source.map;
        let map_error =
            |message: String| SimError::JointMap { path: source.map_name.clone(), message };

        let mut roles = BTreeMap::new();
        for (role, entry) in role_entries {
            let role = *role;
            let joint =
                find(&model, MjtObjBase::mjOBJ_JOINT, &entry.joint, "joint").map_err(map_error)?;
            roles.insert(
                role,
                resolve_joint(&model, joint, entry.sign, entry.offset).map_err(|m| {
                    map_error(format!("role `{}` → joint `{}`: {m}", role.name(), entry.joint))
                })?,
            );
        }
        let torso = find(&model, MjtObjBase::mjOBJ_BODY, &map.torso.body, "torso body")
            .map_err(map_error)?;
        let foot_bodies = [&map.feet.left, &map.feet.right]
            .map(|body| find(&model, MjtObjBase::mjOBJ_BODY, body, "foot body"));
        let foot_bodies = [
            foot_bodies[0].clone().map_err(map_error)?,
            foot_bodies[1].clone().map_err(map_error)?,
        ];

        let geoms = classify_geoms(&model, foot_bodies);
        if !geoms.contains(&GeomKind::Floor) {
            return Err(SimError::Model {
                model: name,
                message: "the model has no floor: no collision geom on the world body".into(),
            });
        }
        give_floor_priority(&mut model, &geoms);

        let qpos0 = initial_pose(&model);
        let mut data = MjData::new(&model);
        data.qpos_mut().copy_from_slice(&qpos0);
        data.forward();
        let hold = holding_controls(&model, &qpos0);
        let standing_height = data.xpos()[torso][2];
        let feet = [0, 1].map(|side| {
            let body = foot_bodies[side];
            Foot { body, sole: sole_outline(&model, &data, &geoms, side, body) }
        });
        let sole_height = [0, 1]
            .map(|side| sole_world(&data, &feet[side]).iter().map(|c| c[2]).sum::<f64>() / 4.0);
        let torso_height = standing_height - (sole_height[0] + sole_height[1]) / 2.0;
        // The world body's subtree is the whole robot (the world has no mass).
        let com = to_frame(&data, torso, data.subtree_com()[0]);
        let legs = measure_legs(&model, &mut data, &roles, &feet, torso);
        drop(data);
        let body = Body { mass: model.body_mass().iter().sum(), torso_height, com, legs };
        Ok(Robot {
            name,
            model,
            roles,
            geoms,
            feet,
            torso,
            qpos0,
            hold,
            standing_height,
            body,
            variants: None,
            source,
            ramps: Variants::default(),
            ground: Ground::Flat,
        })
    }
}

fn read(path: &Path) -> Result<String, SimError> {
    std::fs::read_to_string(path)
        .map_err(|source| SimError::Read { path: path.to_path_buf(), source })
}

fn find(model: &MjModel, kind: MjtObjBase, name: &str, what: &str) -> Result<usize, String> {
    model.name_to_id(kind, name).ok_or_else(|| format!("the model has no {what} named `{name}`"))
}

/// The addresses, actuator and limits of a hinge joint driven by a position
/// actuator.
fn resolve_joint(
    model: &MjModel,
    joint: usize,
    sign: f64,
    offset: f64,
) -> Result<RoleJoint, String> {
    let kind = model.jnt_type()[joint];
    if kind != mjtJoint::mjJNT_HINGE {
        return Err(format!("is a {kind:?} joint; roles need hinge joints"));
    }
    let actuator = (0..model.ffi().nu as usize)
        .find(|&a| {
            model.actuator_trntype()[a] == mjtTrn::mjTRN_JOINT
                && model.actuator_trnid()[a][0] as usize == joint
        })
        .ok_or("has no actuator driving it")?;
    let range = model.jnt_limited()[joint].then(|| model.jnt_range()[joint]);
    Ok(RoleJoint { qpos: model.jnt_qposadr()[joint] as usize, actuator, sign, offset, range })
}

/// Floor = collision geoms of the world body; foot = collision geoms in each
/// foot body's subtree.
fn classify_geoms(model: &MjModel, foot_bodies: [usize; 2]) -> Vec<GeomKind> {
    let parents = model.body_parentid();
    let in_subtree = |mut body: usize, root: usize| loop {
        if body == root {
            return true;
        }
        if body == 0 {
            return false;
        }
        body = parents[body] as usize;
    };
    (0..model.ffi().ngeom as usize)
        .map(|g| {
            let body = model.geom_bodyid()[g] as usize;
            let collides = model.geom_contype()[g] != 0 || model.geom_conaffinity()[g] != 0;
            match (0..2).find(|&side| in_subtree(body, foot_bodies[side])) {
                _ if !collides => GeomKind::Other,
                _ if body == 0 => GeomKind::Floor,
                Some(side) => GeomKind::Foot(side),
                None => GeomKind::Other,
            }
        })
        .collect()
}

/// Makes the floor's friction win every contact (MuJoCo otherwise takes the
/// larger of the two geoms' frictions), so the `friction` context is the
/// floor's coefficient on any model.
fn give_floor_priority(model: &mut MjModel, geoms: &[GeomKind]) {
    let top = model.geom_priority().iter().copied().max().unwrap_or(0);
    for (g, kind) in geoms.iter().enumerate() {
        if *kind == GeomKind::Floor {
            model.geom_priority_mut()[g] = top + 1;
        }
    }
}

fn initial_pose(model: &MjModel) -> Vec<f64> {
    let nkey = model.ffi().nkey as usize;
    let key = model.name_to_id(MjtObjBase::mjOBJ_KEY, "stand").or((nkey > 0).then_some(0));
    match key {
        Some(k) => {
            let nq = model.ffi().nq as usize;
            model.key_qpos()[k * nq..(k + 1) * nq].to_vec()
        }
        None => model.qpos0().to_vec(),
    }
}

/// Position servos hold the initial joint angles; other actuators get 0.
fn holding_controls(model: &MjModel, qpos0: &[f64]) -> Vec<f64> {
    (0..model.ffi().nu as usize)
        .map(|a| {
            let joint = model.actuator_trnid()[a][0] as usize;
            let is_hinge = model.actuator_trntype()[a] == mjtTrn::mjTRN_JOINT
                && model.jnt_type()[joint] == mjtJoint::mjJNT_HINGE;
            if is_hinge { qpos0[model.jnt_qposadr()[joint] as usize] } else { 0.0 }
        })
        .collect()
}

/// The sole of a foot, in its body frame: the bounding rectangle of its
/// collision geoms, seen along the body axis that points down in the initial
/// pose, at the lowest level along that axis.
fn sole_outline(
    model: &MjModel,
    data: &MjData<&MjModel>,
    geoms: &[GeomKind],
    side: usize,
    body: usize,
) -> [[f64; 3]; 4] {
    let body_pos = data.xpos()[body];
    let body_mat = data.xmat()[body];
    // Points of the foot's geom bounding boxes, in the foot body frame.
    let mut points = Vec::new();
    for (g, kind) in geoms.iter().enumerate() {
        if *kind != GeomKind::Foot(side) {
            continue;
        }
        let aabb = model.geom_aabb()[g];
        let (pos, mat) = (data.geom_xpos()[g], data.geom_xmat()[g]);
        for corner in 0..8 {
            let local: [f64; 3] = std::array::from_fn(|i| {
                aabb[i] + if corner >> i & 1 == 1 { aabb[i + 3] } else { -aabb[i + 3] }
            });
            let world: [f64; 3] = std::array::from_fn(|r| {
                pos[r] + (0..3).map(|c| mat[3 * r + c] * local[c]).sum::<f64>()
            });
            points.push(std::array::from_fn(|c| {
                (0..3).map(|r| body_mat[3 * r + c] * (world[r] - body_pos[r])).sum::<f64>()
            }));
        }
    }
    // The body axis closest to world −z (row 2 of the rotation, negated).
    let down_axis =
        (0..3).max_by(|&a, &b| body_mat[6 + a].abs().total_cmp(&body_mat[6 + b].abs())).unwrap();
    let down_sign = -body_mat[6 + down_axis].signum();
    let [u, v] = [(down_axis + 1) % 3, (down_axis + 2) % 3];
    let extent = |axis: usize| {
        let values = points.iter().map(|p: &[f64; 3]| p[axis]);
        (values.clone().fold(f64::INFINITY, f64::min), values.fold(f64::NEG_INFINITY, f64::max))
    };
    let ((u0, u1), (v0, v1), (d0, d1)) = (extent(u), extent(v), extent(down_axis));
    let level = if down_sign > 0.0 { d1 } else { d0 };
    [(u0, v0), (u1, v0), (u1, v1), (u0, v1)].map(|(a, b)| {
        let mut corner = [0.0; 3];
        corner[u] = a;
        corner[v] = b;
        corner[down_axis] = level;
        corner
    })
}

/// A foot's sole corners in world coordinates.
fn sole_world(data: &MjData<&MjModel>, foot: &Foot) -> [[f64; 3]; 4] {
    let (pos, mat) = (data.xpos()[foot.body], data.xmat()[foot.body]);
    foot.sole.map(|c| {
        std::array::from_fn(|r| pos[r] + (0..3).map(|k| mat[3 * r + k] * c[k]).sum::<f64>())
    })
}

/// World point `p` in the frame of `body`.
fn to_frame(data: &MjData<&MjModel>, body: usize, p: [f64; 3]) -> [f64; 3] {
    let (origin, frame) = (data.xpos()[body], data.xmat()[body]);
    std::array::from_fn(|c| (0..3).map(|r| frame[3 * r + c] * (p[r] - origin[r])).sum())
}

/// The legs at the role-zero pose (every role angle 0), in the torso frame;
/// `None` unless the joint map has each leg's hip pitch, knee and ankle pitch.
fn measure_legs(
    model: &MjModel,
    data: &mut MjData<&MjModel>,
    roles: &BTreeMap<Role, RoleJoint>,
    feet: &[Foot; 2],
    torso: usize,
) -> Option<[Leg; 2]> {
    use Role::*;
    let chains = [[LHipPitch, LKnee, LAnklePitch], [RHipPitch, RKnee, RAnklePitch]];
    let joints: Vec<[&RoleJoint; 3]> = chains
        .iter()
        .map(|chain| {
            chain
                .iter()
                .map(|role| roles.get(role))
                .collect::<Option<Vec<_>>>()
                .map(|j| [j[0], j[1], j[2]])
        })
        .collect::<Option<_>>()?;
    for joint in roles.values() {
        data.qpos_mut()[joint.qpos] = joint.offset;
    }
    data.forward();
    let local = |p: [f64; 3]| to_frame(data, torso, p);
    let anchor = |joint: &RoleJoint| {
        let id = (0..model.ffi().njnt as usize)
            .find(|&j| model.jnt_qposadr()[j] as usize == joint.qpos)
            .unwrap();
        local(data.xanchor()[id])
    };
    Some([0, 1].map(|side| {
        let [hip, knee, ankle] = joints[side];
        let corners = sole_world(data, &feet[side]);
        let centre = std::array::from_fn(|k| corners.iter().map(|c| c[k]).sum::<f64>() / 4.0);
        Leg { hip: anchor(hip), knee: anchor(knee), ankle: anchor(ankle), sole: local(centre) }
    }))
}
