//! The built-in locomotion features (thesis sections 4.2 and 5.x).

use serde::{Deserialize, Serialize};

/// Whether larger or smaller values of a feature are better.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Maximize,
    Minimize,
}

impl Direction {
    /// `maximize` or `minimize`, as configs and stores write it.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Maximize => "maximize",
            Direction::Minimize => "minimize",
        }
    }
}

impl std::str::FromStr for Direction {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "maximize" => Ok(Direction::Maximize),
            "minimize" => Ok(Direction::Minimize),
            _ => Err(format!("`{text}` is not a direction; allowed: maximize, minimize")),
        }
    }
}

/// A feature's name, unit, direction and meaning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub direction: Direction,
    pub doc: &'static str,
}

const fn info(
    name: &'static str,
    unit: &'static str,
    direction: Direction,
    doc: &'static str,
) -> FeatureInfo {
    FeatureInfo { name, unit, direction, doc }
}

use Direction::{Maximize, Minimize};

static CATALOG: [FeatureInfo; 10] = [
    info(
        "v_mean",
        "m/s",
        Maximize,
        "forward displacement along the walking direction / time walked",
    ),
    info("tau_total", "N²·m²·s", Minimize, "∫ τᵀτ dt over all actuated joints (eq. 4.6)"),
    info(
        "tau_mean",
        "N²·m²",
        Minimize,
        "(h/t_f)·Σ τᵀτ, the time-averaged squared torque (eq. 5.6)",
    ),
    info(
        "fr_left",
        "1",
        Minimize,
        "largest tangential/normal force ratio at a left-foot contact point (eq. 5.2)",
    ),
    info(
        "fr_right",
        "1",
        Minimize,
        "largest tangential/normal force ratio at a right-foot contact point (eq. 5.2)",
    ),
    info(
        "fr_global",
        "1",
        Minimize,
        "mean tangential/normal ratio over all contact points and samples (eq. 5.3)",
    ),
    info(
        "traj_error_mean",
        "m",
        Minimize,
        "mean distance of the torso from the intended path (eq. 5.4)",
    ),
    info("traj_mse", "m²", Minimize, "mean squared distance of the torso from the intended path"),
    info(
        "duty_factor_diff",
        "1",
        Minimize,
        "|df_left − df_right|, df = fraction of time in contact (eq. 5.7)",
    ),
    info(
        "cop_distance",
        "m",
        Minimize,
        "mean distance of the centre of pressure from the support polygon's centre",
    ),
];

/// The built-in features, in a fixed order.
pub fn catalog() -> &'static [FeatureInfo] {
    &CATALOG
}

/// The built-in feature called `name`.
pub fn feature_info(name: &str) -> Option<&'static FeatureInfo> {
    CATALOG.iter().find(|f| f.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_read_back_from_their_words() {
        for direction in [Direction::Maximize, Direction::Minimize] {
            assert_eq!(direction.as_str().parse::<Direction>(), Ok(direction));
            assert_eq!(serde_json::to_value(direction).unwrap(), direction.as_str());
        }
        assert!("up".parse::<Direction>().is_err());
    }

    #[test]
    fn names_are_unique_snake_case_and_found() {
        for f in catalog() {
            assert!(f.name.chars().all(|c| c.is_ascii_lowercase() || c == '_'), "{}", f.name);
            assert_eq!(feature_info(f.name), Some(f));
        }
        assert_eq!(feature_info("speed"), None);
        assert_eq!(feature_info("v_mean").unwrap().direction, Direction::Maximize);
    }
}
