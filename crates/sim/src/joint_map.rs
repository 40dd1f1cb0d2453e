//! Joint maps: which model joint plays which controller role, and with which
//! sign and offset (`model_angle = offset + sign · role_angle`, radians).

use std::collections::BTreeMap;

use control::Role;
use serde::Deserialize;

/// A parsed joint-map file (see `models/darwin.joints.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointMap {
    /// The MJCF file, relative to the joint-map file (lets `--robot` name
    /// the joint map alone).
    pub model: Option<String>,
    pub roles: BTreeMap<String, RoleJoint>,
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

/// Bodies whose geoms' floor contacts count as each foot's contacts.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Feet {
    pub left: String,
    pub right: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Torso {
    pub body: String,
}

impl JointMap {
    /// Parses and checks a joint map; errors are plain messages (with the TOML
    /// line where there is one) for the caller to prefix with the path.
    pub fn parse(text: &str) -> Result<(JointMap, BTreeMap<Role, RoleJoint>), String> {
        let map: JointMap = toml::from_str(text).map_err(|e| e.to_string())?;
        let mut roles = BTreeMap::new();
        for (name, entry) in &map.roles {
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
            roles.insert(role, entry.clone());
        }
        Ok((map, roles))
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
}
