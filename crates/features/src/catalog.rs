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

/// Some features of the catalog, as a plain value (one bit per catalog
/// entry) so that settings holding one stay `Copy`; written as the list of
/// their names, in catalog order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FeatureSet(u32);

impl FeatureSet {
    /// The catalog features called `names`; the first unknown name is the error.
    pub fn of<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<FeatureSet, String> {
        names.into_iter().try_fold(FeatureSet(0), |set, name| {
            let index = CATALOG.iter().position(|f| f.name == name).ok_or_else(|| {
                let known: Vec<_> = CATALOG.iter().map(|f| f.name).collect();
                format!("`{name}` is not a built-in feature; allowed: {}", known.join(", "))
            })?;
            Ok(FeatureSet(set.0 | 1 << index))
        })
    }

    /// Their names, in catalog order.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        CATALOG.iter().enumerate().filter(move |(i, _)| self.0 >> i & 1 == 1).map(|(_, f)| f.name)
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

impl Serialize for FeatureSet {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.names())
    }
}

impl<'de> Deserialize<'de> for FeatureSet {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let names = Vec::<String>::deserialize(deserializer)?;
        FeatureSet::of(names.iter().map(String::as_str)).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feature_sets_keep_catalog_order_and_read_back() {
        let set = FeatureSet::of(["tau_mean", "v_mean", "tau_mean"]).unwrap();
        assert_eq!(set.names().collect::<Vec<_>>(), ["v_mean", "tau_mean"]);
        let json = serde_json::to_string(&set).unwrap();
        assert_eq!(json, r#"["v_mean","tau_mean"]"#);
        assert_eq!(serde_json::from_str::<FeatureSet>(&json).unwrap(), set);
        assert!(FeatureSet::of([]).unwrap().is_empty());
        let unknown = FeatureSet::of(["speed"]).unwrap_err();
        assert!(
            unknown.contains("`speed` is not a built-in feature; allowed: v_mean"),
            "{unknown}"
        );
        assert!(serde_json::from_str::<FeatureSet>(r#"["speed"]"#).is_err());
    }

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
