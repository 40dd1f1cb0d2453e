//! Joint maps: which model joint plays which controller role, and with which
//! sign and offset (`model_angle = offset + sign · role_angle`, radians);
//! which joints are held fixed; the trial's joint-loop gains; the feet, the
//! torso, the initial keyframe and the robot's own parameter files.

use std::collections::BTreeMap;

use control::Role;
use serde::Deserialize;

/// A parsed joint-map file (see `models/darwin.joints.toml`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointMap {
    /// The MJCF file, relative to the joint-map file (lets `--robot` name
    /// the joint map alone).
    pub model: Option<String>,
    /// The keyframe the robot starts in (default: `stand`, else the first
    /// keyframe, else the model's reference pose).
    pub keyframe: Option<String>,
    /// Default parameter files per controller name, relative to the joint
    /// map: they win over the defaults derived from the body.
    #[serde(default)]
    pub params: BTreeMap<String, String>,
    /// Whether position-held joints get the gravity feed-forward (see
    /// `actuation`): off by default.
    #[serde(default)]
    pub feed_forward: bool,
    pub roles: BTreeMap<String, RoleJoint>,
    /// Model joints held at an angle (rad, model convention) whatever the
    /// controller does; the robot also starts at it.
    #[serde(default)]
    pub fixed: BTreeMap<String, f64>,
    /// Gains of the trial's joint loop per model joint, for actuators that
    /// are not position servos (motors, velocity servos).
    #[serde(default)]
    pub gains: BTreeMap<String, Gains>,
    pub feet: Feet,
    pub torso: Torso,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoleJoint {
    pub joint: String,
    #[serde(default = "plus_one")]
    pub sign: f64,
    #[serde(default)]
    pub offset: f64,
}

fn plus_one() -> f64 {
    1.0
}

/// A joint PD's gains: stiffness N·m/rad, damping N·m·s/rad.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub kp: f64,
    pub kd: f64,
}

/// Bodies whose geoms' floor contacts count as each foot's contacts.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Feet {
    pub left: String,
    pub right: String,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Torso {
    pub body: String,
}

impl JointMap {
    /// Parses and checks a joint map; errors are plain messages (with the TOML
    /// line where there is one) for the caller to prefix with the path.
    pub fn parse(text: &str) -> Result<(JointMap, BTreeMap<Role, RoleJoint>), String> {
        let map: JointMap = toml::from_str(text).map_err(|e| e.to_string())?;
        let roles = map.check()?;
        Ok((map, roles))
    }

    /// The roles by [`Role`], after checking what can be checked without
    /// the model: known roles, signs, offsets, one role per joint, fixed
    /// angles and gains, distinct feet and torso, known controllers.
    pub fn check(&self) -> Result<BTreeMap<Role, RoleJoint>, String> {
        let mut roles = BTreeMap::new();
        let mut joints: BTreeMap<&str, &str> = BTreeMap::new();
        for (name, entry) in &self.roles {
            let role = Role::from_name(name).ok_or_else(|| {
                let allowed: Vec<_> = Role::ALL.iter().map(|r| r.name()).collect();
                format!("unknown role `{name}`; allowed: {}", allowed.join(", "))
            })?;
            if entry.sign != 1.0 && entry.sign != -1.0 {
                return Err(format!("role `{name}`: sign = {} but must be 1 or -1", entry.sign));
            }
            if !entry.offset.is_finite() {
                return Err(format!("role `{name}`: offset must be a finite number of radians"));
            }
            if let Some(other) = joints.insert(&entry.joint, name) {
                return Err(format!(
                    "joint `{}` plays two roles, `{other}` and `{name}`; a joint has one role",
                    entry.joint
                ));
            }
            roles.insert(role, entry.clone());
        }
        for (joint, angle) in &self.fixed {
            if let Some(role) = joints.get(joint.as_str()) {
                return Err(format!(
                    "fixed.{joint}: the joint plays role `{role}`; a fixed joint has no role"
                ));
            }
            if !angle.is_finite() {
                return Err(format!("fixed.{joint} = {angle} must be a finite angle in radians"));
            }
        }
        for (joint, gains) in &self.gains {
            if !(gains.kp > 0.0 && gains.kp.is_finite() && gains.kd >= 0.0 && gains.kd.is_finite())
            {
                return Err(format!(
                    "gains.{joint}: kp = {} and kd = {} must be finite, kp > 0 and kd ≥ 0",
                    gains.kp, gains.kd
                ));
            }
        }
        let Feet { left, right } = &self.feet;
        if left == right {
            return Err(format!(
                "feet.left and feet.right are both `{left}`; the feet are two different bodies"
            ));
        }
        if let Some(foot) = [left, right].into_iter().find(|foot| **foot == self.torso.body) {
            return Err(format!(
                "foot `{foot}` is also the torso body; the torso is the body the feet carry"
            ));
        }
        if let Some(name) = self.params.keys().find(|name| control::controller(name).is_none()) {
            let known: Vec<_> = control::controllers().iter().map(|k| k.name()).collect();
            return Err(format!(
                "params.{name}: unknown controller `{name}`; known: {}",
                known.join(", ")
            ));
        }
        Ok(roles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
        [roles]
        l_knee = { joint = "lk", sign = -1, offset = 0.1 }
        r_knee = { joint = "rk" }
        [feet]
        left = "lf"
        right = "rf"
        [torso]
        body = "t"
    "#;

    #[test]
    fn parses_signs_offsets_and_defaults() {
        let (map, roles) = JointMap::parse(MINIMAL).unwrap();
        assert_eq!(map.feet.left, "lf");
        assert_eq!(roles[&Role::LKnee].sign, -1.0);
        assert_eq!(roles[&Role::LKnee].offset, 0.1);
        assert_eq!(roles[&Role::RKnee].sign, 1.0);
        assert_eq!(roles[&Role::RKnee].offset, 0.0);
        assert!(!map.feed_forward && map.fixed.is_empty() && map.keyframe.is_none());
    }

    #[test]
    fn parses_fixed_joints_gains_keyframe_and_parameter_files() {
        let text = format!(
            "keyframe = \"home\"\nfeed_forward = true\nparams = {{ wbc = \"w.toml\" }}\n{MINIMAL}\n\
             [fixed]\ntorso = 0.2\n[gains]\nlk = {{ kp = 300, kd = 5 }}\n"
        );
        let (map, _) = JointMap::parse(&text).unwrap();
        assert_eq!(map.keyframe.as_deref(), Some("home"));
        assert!(map.feed_forward);
        assert_eq!(map.params["wbc"], "w.toml");
        assert_eq!(map.fixed["torso"], 0.2);
        assert_eq!(map.gains["lk"], Gains { kp: 300.0, kd: 5.0 });
    }

    #[test]
    fn rejects_unknown_roles_bad_signs_and_fields() {
        let unknown = MINIMAL.replace("r_knee", "r_toe");
        assert!(
            JointMap::parse(&unknown)
                .unwrap_err()
                .contains("unknown role `r_toe`; allowed: l_hip_yaw")
        );
        let sign = MINIMAL.replace("sign = -1", "sign = 2");
        assert!(JointMap::parse(&sign).unwrap_err().contains("sign = 2 but must be 1 or -1"));
        let field = MINIMAL.replace("[torso]", "[torso]\nheight = 3");
        assert!(JointMap::parse(&field).unwrap_err().contains("unknown field `height`"));
        let line = JointMap::parse("[roles\n").unwrap_err();
        assert!(line.contains("line 1"), "{line}");
    }

    #[test]
    fn rejects_maps_that_make_no_sense() {
        let cases = [
            (
                MINIMAL.replace("\"rk\"", "\"lk\""),
                "joint `lk` plays two roles, `l_knee` and `r_knee`",
            ),
            (MINIMAL.replace("\"rf\"", "\"lf\""), "feet.left and feet.right are both `lf`"),
            (MINIMAL.replace("\"t\"", "\"rf\""), "foot `rf` is also the torso body"),
            (format!("{MINIMAL}[fixed]\nlk = 0.0\n"), "fixed.lk: the joint plays role `l_knee`"),
            (format!("{MINIMAL}[gains]\nx = {{ kp = -1, kd = 0 }}\n"), "gains.x: kp = -1"),
            (format!("params = {{ walk = \"a.toml\" }}\n{MINIMAL}"), "unknown controller `walk`"),
        ];
        for (text, message) in cases {
            let error = JointMap::parse(&text).unwrap_err();
            assert!(error.contains(message), "{error}");
        }
    }
}
