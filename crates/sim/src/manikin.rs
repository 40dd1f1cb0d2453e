//! The manikin: a humanoid of any height and mass with fixed human
//! proportions, generated as MJCF text per (height, mass) and compiled once
//! per size (the `height` and `mass` context variables).
//!
//! **Proportions** (D. A. Winter, *Biomechanics and Motor Control of Human
//! Movement*, 4th ed., Wiley 2009, ch. 4):
//! - segment lengths as fractions of the height H, Fig. 4.1 (after Drillis
//!   & Contini 1966): greater trochanter (hip) 0.530, knee 0.285, ankle
//!   0.039, shoulder 0.818, chin 0.870; upper arm 0.186, forearm 0.146;
//!   foot length 0.152, foot width 0.055, hip width 0.191, shoulder width
//!   0.259;
//! - segment masses as fractions of the body mass M, centre-of-mass
//!   positions from the proximal end and radii of gyration about the
//!   centre of mass as fractions of the segment length, Table 4.1 (Dempster
//!   via Winter): thigh 0.100 / 0.433 / 0.323, leg (shank) 0.0465 / 0.433 /
//!   0.302, foot 0.0145 / 0.50 / 0.475, upper arm 0.028 / 0.436 / 0.322,
//!   forearm and hand 0.022 / 0.682 / 0.468, trunk-head-neck (greater
//!   trochanter to glenohumeral joint) 0.578 / 0.66 / 0.503. The masses sum
//!   to exactly 1.
//!
//! Winter's radii are about the transverse axes; for the long axis of each
//! segment (not in the table) the inertia is the solid cylinder's
//! `m·r²/2` over the segment's radius (E). Other estimates (E): hip joint
//! centres half the hip width apart, shoulder joints at the shoulder width
//! less the upper arm's radius, limb radii, trunk depth 0.12·H, the ankle a
//! quarter of the foot length ahead of the heel. Each foot touches the
//! floor with four corner spheres, like the other robots. The trunk, head
//! and neck are one rigid body (the free-floating `torso`); arms have
//! shoulder pitch and roll and an elbow; legs the six joints the roles name.
//! Joint angles are the role angles (as in `models/icub.xml`), so the joint
//! map is the identity and is built here, not read from a file.
//!
//! **Servos scale with size.** With geometric similarity at fixed density,
//! gravity torques scale as M·g·H and inertias as M·H², so: torque limit
//! 0.25·M·g·H (329 N·m at 1.75 m and 76.6 kg, the order of human hip and
//! knee strength), kp = 2.5·M·g·H per radian (the limit is reached at 0.1 rad
//! of error), kv = kp·0.02 s·√(H/1.75 m) (time scales as √(H/g)), armature
//! 4.3e-4·M·H² kg·m² (so that √(kp/armature)·dt stays near 0.36, 0.34–0.38
//! for H = 1.6–1.9 m at dt = 2 ms, well inside what implicitfast
//! integrates), joint damping 2% of kv, friction loss 1e-4·M·g·H. Arm servos
//! get a fifth of the leg servos' gains and limit (they only hold the arms).

use std::collections::BTreeMap;
use std::fmt::Write;

use control::Role;
use features::Context;

use crate::SimError;
use crate::joint_map::{Feet, JointMap, RoleJoint, Torso};
use crate::robot::Robot;
use crate::variants::{Mjcf, Source};

/// The built-in name.
pub(crate) const NAME: &str = "manikin";

/// The context variables that choose the manikin's size.
pub(crate) const VARIABLES: [&str; 2] = ["height", "mass"];

/// Size when a context does not set it: the middle of the thesis's nine
/// sets (Table 5.24), 1.75 m at BMI 25.
pub const DEFAULT_HEIGHT: f64 = 1.75;
pub const DEFAULT_MASS: f64 = 25.0 * 1.75 * 1.75;

/// Heights (fractions of H) and lengths, Winter Fig. 4.1.
const HIP: f64 = 0.530;
const KNEE: f64 = 0.285;
const ANKLE: f64 = 0.039;
const SHOULDER: f64 = 0.818;
const CHIN: f64 = 0.870;
const UPPER_ARM: f64 = 0.186;
const FOREARM: f64 = 0.146;
const FOOT_LENGTH: f64 = 0.152;
const FOOT_WIDTH: f64 = 0.055;
const HIP_WIDTH: f64 = 0.191;
const SHOULDER_WIDTH: f64 = 0.259;

/// Estimated radii and depths (fractions of H).
const THIGH_RADIUS: f64 = 0.05;
const SHANK_RADIUS: f64 = 0.033;
const UPPER_ARM_RADIUS: f64 = 0.025;
const FOREARM_RADIUS: f64 = 0.02;
const TRUNK_DEPTH: f64 = 0.12;
const CORNER_RADIUS: f64 = 0.003;
/// The ankle sits this fraction of the foot length ahead of the heel.
const HEEL: f64 = 0.25;

/// One segment of Winter's Table 4.1: mass fraction, CoM from the proximal
/// end and radius of gyration about the CoM (fractions of its length).
struct Segment {
    mass: f64,
    com: f64,
    gyration: f64,
}

const TRUNK_HEAD_NECK: Segment = Segment { mass: 0.578, com: 0.66, gyration: 0.503 };
const THIGH: Segment = Segment { mass: 0.100, com: 0.433, gyration: 0.323 };
const SHANK: Segment = Segment { mass: 0.0465, com: 0.433, gyration: 0.302 };
const FOOT: Segment = Segment { mass: 0.0145, com: 0.5, gyration: 0.475 };
const UPPER_ARM_SEGMENT: Segment = Segment { mass: 0.028, com: 0.436, gyration: 0.322 };
const FOREARM_HAND: Segment = Segment { mass: 0.022, com: 0.682, gyration: 0.468 };

/// The standing crouch of the `stand` keyframe (role angles, rad).
const CROUCH_HIP_PITCH: f64 = -0.3;

/// A manikin's size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Size {
    /// Total height with straight legs, m.
    pub height: f64,
    /// Total mass, kg.
    pub mass: f64,
}

impl Size {
    /// The size a context asks for (defaults for what it does not set).
    pub fn of(context: &Context) -> Size {
        Size {
            height: context.get("height").copied().unwrap_or(DEFAULT_HEIGHT),
            mass: context.get("mass").copied().unwrap_or(DEFAULT_MASS),
        }
    }

    /// Exact key for the model cache.
    pub fn key(self) -> [u64; 2] {
        [self.height.to_bits(), self.mass.to_bits()]
    }
}

/// The manikin of `size`, compiled and bound to its joint map.
pub(crate) fn build(size: Size) -> Result<Robot, SimError> {
    let label = format!("{NAME} (height {} m, mass {} kg)", size.height, size.mass);
    let text = mjcf(size);
    let model = mujoco_rs::prelude::MjModel::from_xml_string(&text)
        .map_err(|e| SimError::Model { model: label.clone(), message: e.to_string() })?;
    let map_name = format!("(generated joint map of {label})");
    let source = Source { mjcf: Mjcf::Text(text.into()), map: joint_map(), map_name };
    Robot::bind(NAME.to_string(), model, source)
}

/// The joint map: every role's joint has the role's name, sign 1, offset 0.
pub(crate) fn joint_map() -> (JointMap, BTreeMap<Role, RoleJoint>) {
    let roles: BTreeMap<Role, RoleJoint> = ROLES
        .iter()
        .map(|&role| (role, RoleJoint { joint: role.name().to_string(), sign: 1.0, offset: 0.0 }))
        .collect();
    let map = JointMap {
        model: None,
        roles: roles.iter().map(|(role, joint)| (role.name().to_string(), joint.clone())).collect(),
        feet: Feet { left: "l_foot".into(), right: "r_foot".into() },
        torso: Torso { body: "torso".into() },
        ..JointMap::default()
    };
    (map, roles)
}

/// The roles the manikin has joints for (no head joints: the head is part
/// of the trunk).
const ROLES: [Role; 18] = [
    Role::LHipYaw,
    Role::LHipRoll,
    Role::LHipPitch,
    Role::LKnee,
    Role::LAnklePitch,
    Role::LAnkleRoll,
    Role::RHipYaw,
    Role::RHipRoll,
    Role::RHipPitch,
    Role::RKnee,
    Role::RAnklePitch,
    Role::RAnkleRoll,
    Role::LShoulderPitch,
    Role::LShoulderRoll,
    Role::LElbow,
    Role::RShoulderPitch,
    Role::RShoulderRoll,
    Role::RElbow,
];

/// Diagonal inertia (x, y, z) of a segment along z: Winter's radius of
/// gyration about the transverse axes, a solid cylinder of `radius` about
/// its long axis.
fn inertia(mass: f64, length: f64, segment: &Segment, radius: f64) -> [f64; 3] {
    let transverse = mass * (segment.gyration * length).powi(2);
    [transverse, transverse, mass * radius * radius / 2.0]
}

/// The MJCF of a manikin of `size`.
pub(crate) fn mjcf(size: Size) -> String {
    let Size { height: h, mass: m } = size;
    let g = 9.81;
    let trunk = (SHOULDER - HIP) * h;
    let head_radius = (1.0 - CHIN) * h / 2.0;
    let torque = 0.25 * m * g * h;
    let kp = 2.5 * m * g * h;
    let kv = kp * 0.02 * (h / 1.75).sqrt();
    let armature = 4.3e-4 * m * h * h;

    // Trunk, head and neck: Winter's segment from the hips to the
    // shoulders; the long-axis inertia from a box of hip width × depth.
    let trunk_mass = TRUNK_HEAD_NECK.mass * m;
    let trunk_transverse = trunk_mass * (TRUNK_HEAD_NECK.gyration * trunk).powi(2);
    let (width, depth) = (HIP_WIDTH * h, TRUNK_DEPTH * h);
    let trunk_long = trunk_mass * (width * width + depth * depth) / 12.0;

    let mut xml = String::new();
    let w = &mut xml;
    // `write!` to a String cannot fail.
    let _ = write!(
        w,
        r#"<mujoco model="manikin">
  <!-- generated by gaitlab (crates/sim/src/manikin.rs) for height {h} m, mass {m} kg -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>
  <size memory="4M"/>
  <default>
    <joint armature="{armature}" damping="{damping}" frictionloss="{friction}"/>
    <position kp="{kp}" kv="{kv}" forcerange="-{torque} {torque}" inheritrange="1"/>
    <geom contype="1" conaffinity="0" mass="0" rgba="0.8 0.7 0.6 1"/>
    <default class="arm">
      <position kp="{arm_kp}" kv="{arm_kv}" forcerange="-{arm_torque} {arm_torque}"/>
    </default>
    <default class="corner">
      <geom type="sphere" size="{corner}" rgba="0.3 0.3 0.3 1"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" contype="1" conaffinity="1" priority="1"
          friction="1.0 0.005 0.0001" rgba="0.35 0.45 0.5 1"/>
    <body name="torso" pos="0 0 {hip_height}">
      <freejoint name="root"/>
      <inertial pos="0 0 {trunk_com}" mass="{trunk_mass}" diaginertia="{trunk_transverse} {trunk_transverse} {trunk_long}"/>
      <geom name="trunk" type="box" pos="0 0 {half_trunk}" size="{half_depth} {half_width} {half_trunk}"/>
      <geom name="head" type="sphere" pos="0 0 {head_centre}" size="{head_radius}"/>
"#,
        damping = 0.02 * kv,
        friction = 1e-4 * m * g * h,
        arm_kp = 0.2 * kp,
        arm_kv = 0.2 * kv,
        arm_torque = 0.2 * torque,
        corner = CORNER_RADIUS * h,
        hip_height = HIP * h,
        trunk_com = TRUNK_HEAD_NECK.com * trunk,
        half_trunk = trunk / 2.0,
        half_depth = depth / 2.0,
        half_width = width / 2.0,
        head_centre = (CHIN - HIP) * h + head_radius,
    );
    for (side, mirror) in [("l", 1.0), ("r", -1.0)] {
        write_limb(w, side, m, &leg(h, mirror), &foot(size, side, mirror));
        write_limb(w, side, m, &arm(h, mirror), "");
    }
    let _ = writeln!(w, "    </body>\n  </worldbody>\n  <actuator>");
    for role in ROLES {
        let class = if role_is_arm(role) { r#" class="arm""# } else { "" };
        let _ = writeln!(w, r#"    <position name="{0}" joint="{0}"{class}/>"#, role.name());
    }
    let _ = writeln!(w, "  </actuator>");
    write_keyframe(w, size);
    let _ = writeln!(w, "</mujoco>");
    xml
}

fn role_is_arm(role: Role) -> bool {
    matches!(
        role,
        Role::LShoulderPitch
            | Role::LShoulderRoll
            | Role::LElbow
            | Role::RShoulderPitch
            | Role::RShoulderRoll
            | Role::RElbow
    )
}

/// A joint of a limb link: its name after the side prefix, axis and range
/// (rad). Axes carry the role convention (see `models/icub.xml`): roll and
/// yaw mirrored, pitch of ankle, shoulder and elbow about −y.
struct Joint {
    name: &'static str,
    axis: [f64; 3],
    range: &'static str,
}

/// A capsule link of a limb: its body (name after the side prefix, position
/// in the parent), the joints that move it, its Winter segment, length and
/// radius (m), and the capsule's ends as fractions of the length.
struct Link {
    name: &'static str,
    pos: [f64; 3],
    joints: Vec<Joint>,
    segment: &'static Segment,
    length: f64,
    radius: f64,
    capsule: [f64; 2],
}

/// A limb of the manikin of mass `mass`: its links, each the child of the
/// one before, with `end` (MJCF text: the foot) inside the last.
fn write_limb(w: &mut String, side: &str, mass: f64, links: &[Link], end: &str) {
    for (depth, link) in links.iter().enumerate() {
        let pad = " ".repeat(6 + 2 * depth);
        let [x, y, z] = link.pos;
        let _ = writeln!(w, r#"{pad}<body name="{side}_{}" pos="{x} {y} {z}">"#, link.name);
        for Joint { name, axis: [ax, ay, az], range } in &link.joints {
            let _ = writeln!(
                w,
                r#"{pad}  <joint name="{side}_{name}" axis="{ax} {ay} {az}" range="{range}"/>"#
            );
        }
        let link_mass = link.segment.mass * mass;
        let [ix, iy, iz] = inertia(link_mass, link.length, link.segment, link.radius);
        let com = link.segment.com * link.length;
        let _ = writeln!(
            w,
            r#"{pad}  <inertial pos="0 0 -{com}" mass="{link_mass}" diaginertia="{ix} {iy} {iz}"/>"#
        );
        let [top, bottom] = link.capsule.map(|f| f * link.length);
        let _ = writeln!(
            w,
            r#"{pad}  <geom name="{side}_{}" type="capsule" fromto="0 0 -{top} 0 0 -{bottom}" size="{}"/>"#,
            link.name, link.radius
        );
    }
    w.push_str(end);
    for depth in (0..links.len()).rev() {
        let _ = writeln!(w, "{}</body>", " ".repeat(6 + 2 * depth));
    }
}

/// Hip (yaw, roll, pitch in one body, all through the hip centre) and
/// knee; the foot hangs from the shank.
fn leg(h: f64, mirror: f64) -> [Link; 2] {
    let (thigh, shank) = ((HIP - KNEE) * h, (KNEE - ANKLE) * h);
    [
        Link {
            name: "thigh",
            pos: [0.0, mirror * HIP_WIDTH * h / 4.0, 0.0],
            joints: vec![
                Joint { name: "hip_yaw", axis: [0.0, 0.0, mirror], range: "-0.8 0.8" },
                Joint { name: "hip_roll", axis: [mirror, 0.0, 0.0], range: "-0.5 0.8" },
                Joint { name: "hip_pitch", axis: [0.0, 1.0, 0.0], range: "-2.0 0.5" },
            ],
            segment: &THIGH,
            length: thigh,
            radius: THIGH_RADIUS * h,
            capsule: [0.1, 0.85],
        },
        Link {
            name: "shank",
            pos: [0.0, 0.0, -thigh],
            joints: vec![Joint { name: "knee", axis: [0.0, 1.0, 0.0], range: "0 2.3" }],
            segment: &SHANK,
            length: shank,
            radius: SHANK_RADIUS * h,
            capsule: [0.1, 0.85],
        },
    ]
}

/// The foot body, inside the shank: ankle pitch and roll, the sole box and
/// its four corner spheres.
fn foot(size: Size, side: &str, mirror: f64) -> String {
    let Size { height: h, mass: m } = size;
    let shank = (KNEE - ANKLE) * h;
    let (foot_length, foot_width, ankle) = (FOOT_LENGTH * h, FOOT_WIDTH * h, ANKLE * h);
    let foot_mass = FOOT.mass * m;
    // Winter's radius of gyration about the transverse and vertical axes;
    // about its long axis a box of foot width × ankle height.
    let foot_transverse = foot_mass * (FOOT.gyration * foot_length).powi(2);
    let foot_long = foot_mass * (foot_width * foot_width + ankle * ankle) / 12.0;
    // Sole: from the heel (HEEL·length behind the ankle) to the toes.
    let sole_centre = (0.5 - HEEL) * foot_length;
    let corner_radius = CORNER_RADIUS * h;
    let (front, back) = (sole_centre + 0.45 * foot_length, sole_centre - 0.45 * foot_length);
    let across = 0.45 * foot_width;
    let corner_z = -ankle + corner_radius;
    format!(
        r#"          <body name="{side}_foot" pos="0 0 -{shank}">
            <joint name="{side}_ankle_pitch" axis="0 -1 0" range="-0.9 0.9"/>
            <joint name="{side}_ankle_roll" axis="{neg_mirror} 0 0" range="-0.5 0.5"/>
            <inertial pos="{sole_centre} 0 -{half_ankle}" mass="{foot_mass}" diaginertia="{foot_long} {foot_transverse} {foot_transverse}"/>
            <geom name="{side}_sole" type="box" pos="{sole_centre} 0 -{half_ankle}" size="{half_length} {half_width} {half_ankle}" contype="0"/>
            <geom name="{side}_sole_fl" class="corner" pos="{front} {across} {corner_z}"/>
            <geom name="{side}_sole_fr" class="corner" pos="{front} -{across} {corner_z}"/>
            <geom name="{side}_sole_bl" class="corner" pos="{back} {across} {corner_z}"/>
            <geom name="{side}_sole_br" class="corner" pos="{back} -{across} {corner_z}"/>
          </body>
"#,
        neg_mirror = -mirror,
        half_ankle = ankle / 2.0,
        half_length = foot_length / 2.0,
        half_width = foot_width / 2.0,
    )
}

/// Shoulder pitch (positive = forward) and roll (positive = away from the
/// body), elbow (positive = bent).
fn arm(h: f64, mirror: f64) -> [Link; 2] {
    let upper_arm = UPPER_ARM * h;
    [
        Link {
            name: "upper_arm",
            pos: [
                0.0,
                mirror * (SHOULDER_WIDTH * h / 2.0 - UPPER_ARM_RADIUS * h),
                (SHOULDER - HIP) * h,
            ],
            joints: vec![
                Joint { name: "shoulder_pitch", axis: [0.0, -1.0, 0.0], range: "-1.0 2.5" },
                Joint { name: "shoulder_roll", axis: [mirror, 0.0, 0.0], range: "0 2.5" },
            ],
            segment: &UPPER_ARM_SEGMENT,
            length: upper_arm,
            radius: UPPER_ARM_RADIUS * h,
            capsule: [0.1, 0.9],
        },
        Link {
            name: "forearm",
            pos: [0.0, 0.0, -upper_arm],
            joints: vec![Joint { name: "elbow", axis: [0.0, -1.0, 0.0], range: "0 2.3" }],
            segment: &FOREARM_HAND,
            length: FOREARM * h,
            radius: FOREARM_RADIUS * h,
            capsule: [0.1, 1.2],
        },
    ]
}

/// `stand`: a flat-footed crouch (hip pitch −0.3, knee 0.6, ankle pitch
/// 0.3 rad) with the soles on the floor, arms hanging, elbows slightly bent.
fn write_keyframe(w: &mut String, size: Size) {
    let h = size.height;
    let (thigh, shank, ankle) = ((HIP - KNEE) * h, (KNEE - ANKLE) * h, ANKLE * h);
    let bend = -CROUCH_HIP_PITCH;
    // The shank leans back by hip pitch + knee = +0.3 rad, i.e. as much as
    // the thigh leans forward: both vertical extents shrink by cos(0.3).
    let torso_z = ankle + (thigh + shank) * bend.cos() - 1e-4 * h;
    let leg = format!("0 0 {} {} {} 0", -bend, 2.0 * bend, bend);
    let arm = "0 0.05 0.2";
    // qpos follows the body tree: per side, the leg then the arm.
    let _ = writeln!(
        w,
        r#"  <keyframe>
    <key name="stand" qpos="0 0 {torso_z} 1 0 0 0  {leg} {arm}  {leg} {arm}"
         ctrl="{leg} {leg} {arm} {arm}"/>
  </keyframe>"#
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use mujoco_rs::prelude::*;

    /// Height of the highest and lowest collision geom points with the
    /// joints at zero (legs straight).
    fn extent(model: &MjModel) -> (f64, f64) {
        let mut data = MjData::new(model);
        data.forward();
        let (mut top, mut bottom) = (f64::NEG_INFINITY, f64::INFINITY);
        for g in 0..model.ffi().ngeom as usize {
            if model.geom_bodyid()[g] == 0 {
                continue;
            }
            let aabb = model.geom_aabb()[g];
            let (pos, mat) = (data.geom_xpos()[g], data.geom_xmat()[g]);
            // The box's extent along world z.
            let reach: f64 = (0..3).map(|k| (mat[6 + k] * aabb[3 + k]).abs()).sum();
            let centre = pos[2] + (0..3).map(|k| mat[6 + k] * aabb[k]).sum::<f64>();
            top = top.max(centre + reach);
            bottom = bottom.min(centre - reach);
        }
        (top, bottom)
    }

    #[test]
    fn total_mass_and_height_are_the_requested_ones() {
        // The thesis's extremes, the default, and the corners of the context ranges.
        for (height, mass) in [
            (1.60, 51.2),
            (1.75, DEFAULT_MASS),
            (1.90, 108.3),
            (0.5, 5.0),
            (0.5, 300.0),
            (2.5, 5.0),
            (2.5, 300.0),
        ] {
            let model = MjModel::from_xml_string(&mjcf(Size { height, mass })).unwrap();
            let total: f64 = model.body_mass().iter().sum();
            assert!(
                (total - mass).abs() < 1e-9 * mass,
                "{height} m: mass {total} kg, asked {mass}"
            );
            let (top, bottom) = extent(&model);
            assert!(
                (top - bottom - height).abs() < 1e-9,
                "{mass} kg: height {} m, asked {height}",
                top - bottom
            );
            assert!(bottom.abs() < 1e-9, "the soles touch the floor with straight legs: {bottom}");
        }
    }

    #[test]
    fn segments_scale_with_height_and_mass() {
        let small = MjModel::from_xml_string(&mjcf(Size { height: 1.6, mass: 50.0 })).unwrap();
        let large = MjModel::from_xml_string(&mjcf(Size { height: 1.9, mass: 100.0 })).unwrap();
        let body =
            |model: &MjModel, name: &str| model.name_to_id(MjtObjBase::mjOBJ_BODY, name).unwrap();
        for name in ["l_thigh", "r_shank", "l_foot", "r_forearm", "torso"] {
            let (a, b) = (body(&small, name), body(&large, name));
            // Masses ∝ M, lengths ∝ H, inertias ∝ M·H².
            assert!((large.body_mass()[b] / small.body_mass()[a] - 2.0).abs() < 1e-12, "{name}");
            let ratio = 2.0 * (1.9f64 / 1.6).powi(2);
            for k in 0..3 {
                assert!(
                    (large.body_inertia()[b][k] / small.body_inertia()[a][k] - ratio).abs() < 1e-9,
                    "{name}"
                );
            }
            for k in 0..3 {
                let (p, q) = (small.body_pos()[a][k], large.body_pos()[b][k]);
                assert!((q - p * 1.9 / 1.6).abs() < 1e-12, "{name} position {p} → {q}");
            }
        }
        // Servo torque limits ∝ M·H.
        let limit = |model: &MjModel| model.actuator_forcerange()[0][1];
        assert!((limit(&large) / limit(&small) - 2.0 * 1.9 / 1.6).abs() < 1e-12);
    }

    #[test]
    fn the_generated_joint_map_names_existing_joints() {
        let model = MjModel::from_xml_string(&mjcf(Size { height: 1.75, mass: 70.0 })).unwrap();
        let (map, roles) = joint_map();
        assert_eq!(roles.len(), ROLES.len());
        for joint in roles.values() {
            assert!(
                model.name_to_id(MjtObjBase::mjOBJ_JOINT, &joint.joint).is_some(),
                "{}",
                joint.joint
            );
        }
        assert!(model.name_to_id(MjtObjBase::mjOBJ_BODY, &map.torso.body).is_some());
    }
}
