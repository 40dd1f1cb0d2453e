//! A robot: a compiled MuJoCo model plus what the trial needs to know about
//! it (which joint plays which role, the feet, the torso, the floor, the
//! initial pose), resolved once; trials run on its pool of workspaces.

use std::collections::BTreeMap;
use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use control::{Body, ControllerKind, Leg, ParamSpec, Role, Size, defaults};
use features::Context;
use mujoco_rs::mujoco_c::{mj_fullM, mjtJoint, mjtTrn};
use mujoco_rs::prelude::*;

use crate::actuation::{ActuatorKind, JointDrive, JointLoop, TorqueActuator, derived_gains};
use crate::joint_map::{self, JointMap};
use crate::manikin;
use crate::ramp::{self, Ground};
use crate::sole::{self, Sole};
use crate::variants::{Mjcf, Source, Variants};
use crate::workspace::Pool;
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

/// The parameter files shipped for the built-in robots: (robot,
/// controller, file name, text). They stay these robots' defaults, so runs
/// made with them read and resume unchanged.
const BUILT_IN_PARAMS: &[(&str, &str, &str, &str)] = &[
    (
        "darwin",
        "cpg",
        "cpg-darwin-default.toml",
        include_str!("../../../params/cpg-darwin-default.toml"),
    ),
    (
        "darwin",
        "cpg_feedback",
        "cpg-feedback-darwin-default.toml",
        include_str!("../../../params/cpg-feedback-darwin-default.toml"),
    ),
    ("icub", "zmp", "zmp-icub-default.toml", include_str!("../../../params/zmp-icub-default.toml")),
    (
        "icub",
        "zmp_fb",
        "zmp_fb-icub-default.toml",
        include_str!("../../../params/zmp_fb-icub-default.toml"),
    ),
    ("icub", "wbc", "wbc-icub-default.toml", include_str!("../../../params/wbc-icub-default.toml")),
    (
        manikin::NAME,
        "wbc",
        "wbc-manikin-default.toml",
        include_str!("../../../params/wbc-manikin-default.toml"),
    ),
];

/// Names of the built-in robots: those with a fixed MJCF, then the
/// generated `manikin`.
pub fn robot_names() -> Vec<&'static str> {
    BUILT_IN.iter().map(|b| b.name).chain([manikin::NAME]).collect()
}

/// How a controller role reaches the model.
#[derive(Debug, Clone)]
pub(crate) struct RoleJoint {
    pub joint: usize,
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
    /// The sole, in the foot body's frame.
    pub sole: Sole,
}

impl Foot {
    /// The sole's centre in the foot body's frame.
    pub fn centre(&self) -> [f64; 3] {
        self.sole.centre
    }
}

/// The pose a robot starts in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StartPose {
    /// A keyframe: the joint map's `keyframe`, else `stand`; `fallback` when
    /// neither was there and it is the model's first keyframe.
    Keyframe { name: String, fallback: bool },
    /// The model's reference pose `qpos0` (no keyframe at all).
    Reference,
}

/// Where a robot's default parameters for a controller come from.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamSource {
    /// A parameter file: the joint map's, a shipped one, or `--params`.
    File(String),
    /// Derived from the body (control's `defaults`).
    Derived,
}

impl std::fmt::Display for ParamSource {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            ParamSource::File(file) => f.write_str(file),
            ParamSource::Derived => f.write_str("(derived from the robot's body)"),
        }
    }
}

/// The parameter table of a controller on a robot.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamRanges {
    /// What an optimizer searches when an experiment gives no range: the
    /// controller's table on the robots it was written for (the built-in
    /// ones), else the table scaled to the robot's body.
    pub search: Vec<ParamSpec>,
    /// What parameter files and explicit ranges may use: the union of the
    /// table and `search`.
    pub allowed: Vec<ParamSpec>,
}

/// A loaded robot, shared read-only by all trials (and threads).
pub struct Robot {
    pub(crate) name: String,
    pub(crate) model: MjModel,
    pub(crate) roles: BTreeMap<Role, RoleJoint>,
    /// Every actuated joint the trial can hold at an angle, in actuator
    /// order.
    pub(crate) drives: Vec<JointDrive>,
    /// Joints held at the joint map's `fixed` angle: (joint id, angle).
    pub(crate) fixed: Vec<(usize, f64)>,
    /// Whether position-held joints get the gravity feed-forward.
    pub(crate) feed_forward: bool,
    pub(crate) start: StartPose,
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
    /// Parameter files by controller name: (what to call it, its text).
    param_files: BTreeMap<String, (String, String)>,
    /// Whether the controllers' tables were written for this robot (the
    /// built-in ones): it then searches them unscaled.
    reference: bool,
    /// For a robot whose model depends on the context (the manikin): the
    /// models compiled per size. `None` for a fixed model.
    variants: Option<Variants<[u64; 2]>>,
    /// The MJCF and joint map it was built from, for its variants.
    pub(crate) source: Source,
    /// This robot with a ramp, per angle (bits).
    ramps: Variants<u64>,
    /// What the trial measures positions against.
    pub(crate) ground: Ground,
    /// The model copies (with a context applied) and data trials run on.
    pub(crate) workspaces: Pool,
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
        let built_in_params = |name: &str| {
            BUILT_IN_PARAMS
                .iter()
                .filter(|(robot, ..)| *robot == name)
                .map(|(_, controller, file, text)| {
                    (controller.to_string(), (format!("(built-in {file})"), text.to_string()))
                })
                .collect::<BTreeMap<_, _>>()
        };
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
            base.param_files = built_in_params(robot);
            base.reference = true;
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
            let mut loaded =
                Robot::bind_text(robot.to_string(), model, mjcf, &map_text, &map_name)?;
            let mut files = built_in_params(robot);
            files.extend(param_files(&map_text, &map_name, joint_map)?);
            loaded.param_files = files;
            loaded.reference = true;
            return Ok(loaded);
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
        let mut loaded =
            Robot::bind_text(robot.to_string(), model, Mjcf::File(mjcf), &map_text, &map_name)?;
        loaded.param_files = param_files(&map_text, &map_name, Some(&map_path))?;
        Ok(loaded)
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

    /// The body's measures that parameters scale with (`None` without leg
    /// geometry).
    pub fn size(&self) -> Option<Size> {
        Size::of(&self.body)
    }

    /// The pose trials start in.
    pub fn start_pose(&self) -> &StartPose {
        &self.start
    }

    /// Checks that the joint map gives every role `controller` drives and
    /// cannot do without ([`ControllerKind::optional_roles`]).
    pub fn check_controller(&self, controller: &dyn ControllerKind) -> Result<(), SimError> {
        let needed = |role: &&Role| !controller.optional_roles().contains(role);
        match controller.roles().iter().filter(needed).find(|role| !self.roles.contains_key(role)) {
            Some(role) => Err(SimError::MissingRole {
                controller: controller.name().to_string(),
                robot: self.name.clone(),
                role: role.name(),
            }),
            None => Ok(()),
        }
    }

    /// The parameter ranges of controller `kind` on this robot.
    pub fn param_ranges(&self, kind: &dyn ControllerKind) -> ParamRanges {
        match self.size().filter(|_| !self.reference) {
            Some(size) => ParamRanges {
                search: defaults::search_ranges(kind, &size),
                allowed: defaults::allowed_ranges(kind, &size),
            },
            None => ParamRanges { search: kind.params().to_vec(), allowed: kind.params().to_vec() },
        }
    }

    /// The default parameters of controller `kind` on this robot: the joint
    /// map's file for it (or a built-in robot's shipped file), else values
    /// derived from the body within the search ranges.
    pub fn default_params(
        &self,
        kind: &dyn ControllerKind,
    ) -> Result<(ParamSource, Vec<f64>), SimError> {
        if let Some((label, text)) = self.param_files.get(kind.name()) {
            let values = self.param_values(kind, label, text, &[])?;
            return Ok((ParamSource::File(label.clone()), values));
        }
        let size = self.size().ok_or_else(|| SimError::Params {
            origin: format!("robot `{}`", self.name),
            message: format!(
                "no parameter file for controller `{}`, and no leg geometry (hip pitch, knee and \
                 ankle pitch roles) to derive parameters from; give a parameter file",
                kind.name()
            ),
        })?;
        let search = self.param_ranges(kind).search;
        let values = defaults::default_values(kind, &size)
            .into_iter()
            .zip(&search)
            .map(|(value, spec)| value.clamp(spec.min, spec.max))
            .collect();
        Ok((ParamSource::Derived, values))
    }

    /// The parameters of controller `kind` for a trial: the parameter file
    /// `file` (else [`Robot::default_params`]), then the `overrides` (id,
    /// value), checked against the allowed ranges.
    pub fn load_params(
        &self,
        kind: &dyn ControllerKind,
        file: Option<&Path>,
        overrides: &[(String, f64)],
    ) -> Result<(ParamSource, Vec<f64>), SimError> {
        let (source, text) = match file {
            Some(path) => (path.display().to_string(), read(path)?),
            None if overrides.is_empty() => return self.default_params(kind),
            None => {
                let (source, values) = self.default_params(kind)?;
                let specs = kind.params().iter();
                let named = specs.map(|s| s.id.to_string()).zip(values).chain(overrides.to_vec());
                let values = named.collect();
                let allowed = self.param_ranges(kind).allowed;
                let values = control::resolve_params(&allowed, &values).map_err(|e| {
                    SimError::Params { origin: source.to_string(), message: e.to_string() }
                })?;
                return Ok((source, values));
            }
        };
        let values = self.param_values(kind, &source, &text, overrides)?;
        Ok((ParamSource::File(source), values))
    }

    /// A parameter file's values for `kind` with `overrides`, checked
    /// against the allowed ranges.
    fn param_values(
        &self,
        kind: &dyn ControllerKind,
        source: &str,
        text: &str,
        overrides: &[(String, f64)],
    ) -> Result<Vec<f64>, SimError> {
        let error = |message: String| SimError::Params { origin: source.to_string(), message };
        let (controller, mut values) =
            control::parse_param_file(text).map_err(|e| error(e.to_string()))?;
        if controller != kind.name() {
            return Err(error(format!(
                "parameters are for controller `{controller}`, not `{}`",
                kind.name()
            )));
        }
        values.extend(overrides.iter().cloned());
        control::resolve_params(&self.param_ranges(kind).allowed, &values)
            .map_err(|e| error(e.to_string()))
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
        check_bodies(&model, map, foot_bodies, torso).map_err(map_error)?;

        let geoms = classify_geoms(&model, foot_bodies);
        if !geoms.contains(&GeomKind::Floor) {
            return Err(SimError::Model {
                model: name,
                message: "the model has no floor: no collision geom on the world body".into(),
            });
        }
        give_floor_priority(&mut model, &geoms);

        let (mut qpos0, start) =
            initial_pose(&model, map.keyframe.as_deref()).map_err(map_error)?;
        let mut fixed = Vec::new();
        for (joint_name, &angle) in &map.fixed {
            let joint = find(&model, MjtObjBase::mjOBJ_JOINT, joint_name, "joint")
                .map_err(|m| map_error(format!("fixed.{joint_name}: {m}")))?;
            qpos0[model.jnt_qposadr()[joint] as usize] = angle;
            fixed.push((joint, angle));
        }
        let mut data = MjData::new(&model);
        data.qpos_mut().copy_from_slice(&qpos0);
        data.forward();
        let standing_height = data.xpos()[torso][2];
        let feet = [0, 1].map(|side| {
            let body = foot_bodies[side];
            Foot { body, sole: sole::sole(&model, &data, &geoms, side, body) }
        });
        let sole_height = [0, 1]
            .map(|side| sole_world(&data, &feet[side]).iter().map(|c| c[2]).sum::<f64>() / 4.0);
        let torso_height = standing_height - (sole_height[0] + sole_height[1]) / 2.0;
        // The world body's subtree is the whole robot (the world has no mass).
        let com = to_frame(&data, torso, data.subtree_com()[0]);
        let extent = |foot: &Foot, axis: usize| {
            let values = foot.sole.outline.iter().map(|c| c[axis]);
            values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min)
        };
        let foot = [0, 1].map(|axis| (extent(&feet[0], axis) + extent(&feet[1], axis)) / 2.0);
        let drives = resolve_drives(&model, &mut data, map, &qpos0, foot_bodies, torso_height, com)
            .map_err(map_error)?;
        for (role, joint) in &roles {
            if !drives.iter().any(|drive| drive.actuator == joint.actuator) {
                let kind = ActuatorKind::of(&model, joint.actuator);
                return Err(map_error(format!(
                    "role `{}`: its joint's actuator is an {}, which the trial cannot drive \
                     (position servos, motors, velocity servos and actuators affine in their \
                     control without activation dynamics)",
                    role.name(),
                    kind.name()
                )));
            }
        }
        for &(joint, _) in &fixed {
            if !drives.iter().any(|drive| drive.joint == joint) {
                return Err(map_error(format!(
                    "fixed.{}: the joint has no actuator the trial can hold it with",
                    model.id_to_name(MjtObjBase::mjOBJ_JOINT, joint).unwrap_or("?")
                )));
            }
        }
        let mut feet = feet;
        let weight = model.body_mass().iter().sum::<f64>() * norm(model.opt().gravity);
        for (side, role) in [Role::LAnklePitch, Role::RAnklePitch].into_iter().enumerate() {
            if let Some(joint) = roles.get(&role) {
                hold_with_ankle(&model, &data, &mut feet[side], joint, weight);
            }
        }
        let hold = holding_controls(&model, &drives);
        let legs = measure_legs(&mut data, &roles, &feet, torso);
        drop(data);
        let body = Body { mass: model.body_mass().iter().sum(), torso_height, com, legs, foot };
        Ok(Robot {
            name,
            model,
            roles,
            drives,
            fixed,
            feed_forward: map.feed_forward,
            start,
            geoms,
            feet,
            torso,
            qpos0,
            hold,
            standing_height,
            body,
            param_files: BTreeMap::new(),
            reference: false,
            variants: None,
            workspaces: Pool::default(),
            source,
            ramps: Variants::default(),
            ground: Ground::Flat,
        })
    }
}

/// The parameter files a joint map names (`params`), read relative to it:
/// controller name → (path, text). `map_path` is `None` for a built-in map.
fn param_files(
    map_text: &str,
    map_name: &str,
    map_path: Option<&Path>,
) -> Result<BTreeMap<String, (String, String)>, SimError> {
    let map_error = |message: String| SimError::JointMap { path: map_name.to_string(), message };
    let (map, _) = JointMap::parse(map_text).map_err(map_error)?;
    let folder = map_path.and_then(Path::parent).unwrap_or(Path::new("."));
    map.params
        .into_iter()
        .map(|(controller, file)| {
            let path = folder.join(&file);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                map_error(format!("params.{controller}: cannot read {}: {e}", path.display()))
            })?;
            Ok((controller, (path.display().to_string(), text)))
        })
        .collect()
}

/// Refuses feet and torso that cannot be: one foot inside the other's
/// subtree, or a foot whose subtree holds the torso (the whole robot would
/// be a foot).
fn check_bodies(
    model: &MjModel,
    map: &JointMap,
    feet: [usize; 2],
    torso: usize,
) -> Result<(), String> {
    let names = [&map.feet.left, &map.feet.right];
    for side in 0..2 {
        if in_subtree(model, feet[1 - side], feet[side]) {
            return Err(format!(
                "foot `{}` is inside foot `{}`'s subtree; the feet are two separate bodies",
                names[1 - side],
                names[side]
            ));
        }
        if in_subtree(model, torso, feet[side]) {
            return Err(format!(
                "the torso `{}` is inside foot `{}`'s subtree: the foot would be the whole robot",
                map.torso.body, names[side]
            ));
        }
    }
    Ok(())
}

/// Whether `body` is `root` or below it.
fn in_subtree(model: &MjModel, mut body: usize, root: usize) -> bool {
    let parents = model.body_parentid();
    loop {
        if body == root {
            return true;
        }
        if body == 0 {
            return false;
        }
        body = parents[body] as usize;
    }
}

/// Every actuated hinge or slide joint's drive (see [`JointDrive`]), with
/// the joint loop's gains from the map's `[gains]` or derived from the body
/// ([`derived_gains`]); `data` is at the initial pose `qpos0`.
fn resolve_drives(
    model: &MjModel,
    data: &mut MjData<&MjModel>,
    map: &JointMap,
    qpos0: &[f64],
    feet: [usize; 2],
    torso_height: f64,
    com: [f64; 3],
) -> Result<Vec<JointDrive>, String> {
    let nv = model.ffi().nv as usize;
    let mut inertia = vec![0.0; nv * nv];
    // SAFETY: the model is the data's own; the buffer holds nv² numbers.
    unsafe { mj_fullM(model.ffi(), data.ffi(), inertia.as_mut_ptr()) };
    let mass: f64 = model.body_mass().iter().sum();
    let gravity = model.opt().gravity;
    let g = gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
    let com_height = torso_height + com[2];
    let pendulum_time = (com_height.max(1e-3) / g.max(1e-9)).sqrt();
    let dt = model.opt().timestep;
    let mut gains: BTreeMap<usize, joint_map::Gains> = BTreeMap::new();
    for (joint_name, entry) in &map.gains {
        let joint = find(model, MjtObjBase::mjOBJ_JOINT, joint_name, "joint")
            .map_err(|m| format!("gains.{joint_name}: {m}"))?;
        gains.insert(joint, *entry);
    }
    let mut drives = Vec::new();
    for a in 0..model.ffi().nu as usize {
        if model.actuator_trntype()[a] != mjtTrn::mjTRN_JOINT {
            continue;
        }
        let joint = model.actuator_trnid()[a][0] as usize;
        if !matches!(model.jnt_type()[joint], mjtJoint::mjJNT_HINGE | mjtJoint::mjJNT_SLIDE) {
            continue;
        }
        let kind = ActuatorKind::of(model, a);
        let name = || model.id_to_name(MjtObjBase::mjOBJ_JOINT, joint).unwrap_or("?");
        let (qpos, dof) = (model.jnt_qposadr()[joint] as usize, model.jnt_dofadr()[joint] as usize);
        let pd = match kind {
            ActuatorKind::Unsupported => continue,
            ActuatorKind::Position { kp, .. } => {
                if gains.contains_key(&joint) {
                    return Err(format!(
                        "gains.{}: the joint has a position servo (kp {kp}), which holds it with \
                         its own gains; [gains] is for motors and velocity servos",
                        name()
                    ));
                }
                None
            }
            _ => {
                let torque = TorqueActuator::new(model, a)?;
                let (gains, derived) = match gains.get(&joint) {
                    Some(entry) => (*entry, false),
                    None => {
                        let body = model.jnt_bodyid()[joint] as usize;
                        let leg = feet.iter().any(|&foot| in_subtree(model, foot, body));
                        let load = if leg {
                            mass * g * com_height
                        } else {
                            g * model.body_subtreemass()[body]
                                * axis_distance(data, joint, data.subtree_com()[body])
                        };
                        (derived_gains(load, inertia[dof * nv + dof], pendulum_time, dt), true)
                    }
                };
                Some(JointLoop { gains, derived, torque })
            }
        };
        drives.push(JointDrive {
            actuator: a,
            joint,
            qpos,
            dof,
            gear: model.actuator_gear()[a][0],
            kind,
            pd,
            hold: qpos0[qpos],
            range: model.jnt_limited()[joint].then(|| model.jnt_range()[joint]),
        });
    }
    Ok(drives)
}

/// Moves `foot`'s sole centre to where its ankle pitch `joint` can hold the
/// robot's `weight` ([`Sole::hold_with_ankle`]), from the actuator's torque
/// range at the initial pose (`data`).
fn hold_with_ankle(
    model: &MjModel,
    data: &MjData<&MjModel>,
    foot: &mut Foot,
    joint: &RoleJoint,
    weight: f64,
) {
    let Ok(actuator) = TorqueActuator::new(model, joint.actuator) else { return };
    let [low, high] = actuator.range(data.qpos()[joint.qpos], 0.0);
    let reach = low.abs().min(high.abs()) / weight;
    let (pos, mat) = (data.xpos()[foot.body], data.xmat()[foot.body]);
    let rotate = |v: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|c| (0..3).map(|r| mat[3 * r + c] * v[r]).sum())
    };
    let anchor = data.xanchor()[joint.joint];
    let anchor = rotate(std::array::from_fn(|k| anchor[k] - pos[k]));
    foot.sole.hold_with_ankle(anchor, rotate(data.xaxis()[joint.joint]), reach);
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The distance of world point `p` from `joint`'s axis.
fn axis_distance(data: &MjData<&MjModel>, joint: usize, p: [f64; 3]) -> f64 {
    let (anchor, axis) = (data.xanchor()[joint], data.xaxis()[joint]);
    let d: [f64; 3] = std::array::from_fn(|k| p[k] - anchor[k]);
    let along: f64 = (0..3).map(|k| d[k] * axis[k]).sum();
    (0..3).map(|k| (d[k] - along * axis[k]).powi(2)).sum::<f64>().sqrt()
}

fn read(path: &Path) -> Result<String, SimError> {
    std::fs::read_to_string(path)
        .map_err(|source| SimError::Read { path: path.to_path_buf(), source })
}

fn find(model: &MjModel, kind: MjtObjBase, name: &str, what: &str) -> Result<usize, String> {
    model.name_to_id(kind, name).ok_or_else(|| format!("the model has no {what} named `{name}`"))
}

/// The addresses, actuator and limits of a hinge joint with an actuator.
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
    Ok(RoleJoint {
        joint,
        qpos: model.jnt_qposadr()[joint] as usize,
        actuator,
        sign,
        offset,
        range,
    })
}

/// Floor = collision geoms of the world body; foot = collision geoms in each
/// foot body's subtree.
fn classify_geoms(model: &MjModel, foot_bodies: [usize; 2]) -> Vec<GeomKind> {
    (0..model.ffi().ngeom as usize)
        .map(|g| {
            let body = model.geom_bodyid()[g] as usize;
            let collides = model.geom_contype()[g] != 0 || model.geom_conaffinity()[g] != 0;
            match (0..2).find(|&side| in_subtree(model, body, foot_bodies[side])) {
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

/// The initial generalized positions: the keyframe the map names, else
/// `stand`, else the first keyframe, else the model's reference pose.
fn initial_pose(model: &MjModel, named: Option<&str>) -> Result<(Vec<f64>, StartPose), String> {
    let nkey = model.ffi().nkey as usize;
    let nq = model.ffi().nq as usize;
    let key_name =
        |k: usize| model.id_to_name(MjtObjBase::mjOBJ_KEY, k).unwrap_or_default().to_string();
    let (key, fallback) = match named {
        Some(name) => {
            let key = model.name_to_id(MjtObjBase::mjOBJ_KEY, name).ok_or_else(|| {
                let names: Vec<String> = (0..nkey).map(key_name).collect();
                format!(
                    "keyframe = \"{name}\": the model has no such keyframe (it has: {})",
                    if names.is_empty() { "none".to_string() } else { names.join(", ") }
                )
            })?;
            (Some(key), false)
        }
        None => match model.name_to_id(MjtObjBase::mjOBJ_KEY, "stand") {
            Some(key) => (Some(key), false),
            None => ((nkey > 0).then_some(0), true),
        },
    };
    Ok(match key {
        Some(k) => (
            model.key_qpos()[k * nq..(k + 1) * nq].to_vec(),
            StartPose::Keyframe { name: key_name(k), fallback },
        ),
        None => (model.qpos0().to_vec(), StartPose::Reference),
    })
}

/// The controls that hold the initial pose: a position servo's is its
/// joint's initial angle (times the gear); every other actuator starts at 0
/// (the trial's joint loops set the others' at each physics step).
fn holding_controls(model: &MjModel, drives: &[JointDrive]) -> Vec<f64> {
    let mut controls = vec![0.0; model.ffi().nu as usize];
    for drive in drives.iter().filter(|drive| drive.pd.is_none()) {
        controls[drive.actuator] = drive.gear * drive.hold;
    }
    controls
}

/// A foot's sole corners in world coordinates.
fn sole_world(data: &MjData<&MjModel>, foot: &Foot) -> [[f64; 3]; 4] {
    let (pos, mat) = (data.xpos()[foot.body], data.xmat()[foot.body]);
    foot.sole.outline.map(|c| {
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
    let anchor = |joint: &RoleJoint| local(data.xanchor()[joint.joint]);
    Some([0, 1].map(|side| {
        let [hip, knee, ankle] = joints[side];
        let foot = &feet[side];
        let centre = if foot.sole.rectangle && !foot.sole.held {
            let corners = sole_world(data, foot);
            std::array::from_fn(|k| corners.iter().map(|c| c[k]).sum::<f64>() / 4.0)
        } else {
            let (pos, mat) = (data.xpos()[foot.body], data.xmat()[foot.body]);
            let c = foot.centre();
            std::array::from_fn(|r| pos[r] + (0..3).map(|k| mat[3 * r + k] * c[k]).sum::<f64>())
        };
        let axis_point = |role: Role| roles.get(&role).map_or(anchor(hip), anchor);
        let (yaw, roll, ankle_roll) =
            [(LHipYaw, LHipRoll, LAnkleRoll), (RHipYaw, RHipRoll, RAnkleRoll)][side];
        Leg {
            hip: anchor(hip),
            hip_yaw: axis_point(yaw),
            hip_roll: axis_point(roll),
            knee: anchor(knee),
            ankle: anchor(ankle),
            ankle_roll: roles.get(&ankle_roll).map_or(anchor(ankle), anchor),
            sole: local(centre),
        }
    }))
}
