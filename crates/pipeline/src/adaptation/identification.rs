//! The identification's settings as a user chooses them and as a store
//! keeps them: which features of D_s identify (`--features`), and the key
//! stored with every decision (`c_s=10,c_d=0.7,mode=thesis,features=…`).

use std::fmt;
use std::str::FromStr;

use analysis::{IdentificationMode, IdentificationOptions, SensitivityData};
use store::Store;

use crate::error::Error;

/// Which features of D_s choose x_id (Algs. 5–6) and identify θ_id (Alg. 7).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum IdFeatures {
    /// The exploration's objectives, as the thesis (7.3.1: D_s holds the
    /// indicators that were optimized).
    #[default]
    Objectives,
    /// Every feature of D_s (what gaitlab used before the choice existed).
    All,
    /// These features of D_s.
    List(Vec<String>),
}

impl fmt::Display for IdFeatures {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IdFeatures::Objectives => f.write_str("objectives"),
            IdFeatures::All => f.write_str("all"),
            IdFeatures::List(names) => f.write_str(&names.join(",")),
        }
    }
}

/// `objectives`, `all`, or a comma-separated list of feature names.
impl FromStr for IdFeatures {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "objectives" => Ok(IdFeatures::Objectives),
            "all" => Ok(IdFeatures::All),
            list => {
                let names: Vec<String> = list.split(',').map(|n| n.trim().to_owned()).collect();
                if names.iter().any(String::is_empty) {
                    return Err(format!(
                        "`{text}` has an empty feature name; give objectives, all, or feature names separated by commas"
                    ));
                }
                Ok(IdFeatures::List(names))
            }
        }
    }
}

impl IdFeatures {
    /// The features for [`IdentificationOptions::features`] on D_s of
    /// `store` (`None`: all of them), each checked to be in D_s.
    pub fn resolve(
        &self,
        store: &Store,
        data: &SensitivityData,
    ) -> Result<Option<Vec<String>>, Error> {
        let names = match self {
            IdFeatures::All => return Ok(None),
            IdFeatures::Objectives => store.objectives()?.into_iter().map(|o| o.feature).collect(),
            IdFeatures::List(names) => names.clone(),
        };
        let options =
            IdentificationOptions { features: Some(names), ..IdentificationOptions::friction() };
        options
            .feature_indices(data)
            .map_err(|e| Error::usage(format!("--features {self}: {e}")))?;
        Ok(options.features)
    }
}

/// The identification settings as stored with each decision:
/// `c_s=10,c_d=0.7,mode=thesis,features=v_mean+tau_mean` (`features=all`
/// for every feature of D_s).
pub fn settings_key(options: &IdentificationOptions) -> String {
    let mode = match options.mode {
        IdentificationMode::Thesis => "thesis",
        IdentificationMode::Normalized => "normalized",
    };
    let features = options.features.as_ref().map_or("all".to_owned(), |names| names.join("+"));
    format!(
        "c_s={},c_d={},mode={mode},features={features}",
        options.min_successes, options.dispersion_ratio
    )
}

/// The identification features a stored settings key names; `None` for
/// every feature of D_s: `features=all`, or a key written before the
/// features were recorded (when every feature identified).
pub fn key_features(key: &str) -> Option<Vec<String>> {
    let features = key.split(',').find_map(|part| part.strip_prefix("features="))?;
    (features != "all").then(|| features.split('+').map(str::to_owned).collect())
}

/// A settings key as people read it: one written before the features were
/// recorded says `features=all`, what it used.
pub fn describe_key(key: &str) -> String {
    if key.split(',').any(|part| part.starts_with("features=")) {
        key.to_owned()
    } else {
        format!("{key},features=all")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_read_back_and_keys_say_the_features() {
        for text in ["objectives", "all", "v_mean,tau_mean"] {
            assert_eq!(text.parse::<IdFeatures>().unwrap().to_string(), text);
        }
        assert_eq!(
            " v_mean , cop_distance".parse::<IdFeatures>(),
            Ok(IdFeatures::List(vec!["v_mean".into(), "cop_distance".into()]))
        );
        assert!("v_mean,,tau_mean".parse::<IdFeatures>().unwrap_err().contains("empty feature"));
        assert_eq!(IdFeatures::default(), IdFeatures::Objectives);

        let mut options = IdentificationOptions::slope();
        assert_eq!(settings_key(&options), "c_s=10,c_d=0.7,mode=thesis,features=all");
        assert_eq!(key_features(&settings_key(&options)), None);
        options.features = Some(vec!["v_mean".into(), "tau_mean".into()]);
        let key = settings_key(&options);
        assert_eq!(key, "c_s=10,c_d=0.7,mode=thesis,features=v_mean+tau_mean");
        assert_eq!(key_features(&key), Some(vec!["v_mean".into(), "tau_mean".into()]));
        assert_eq!(describe_key(&key), key);
        // A key of a store written before: every feature identified.
        let old = "c_s=3,c_d=0.7,mode=thesis";
        assert_eq!(key_features(old), None);
        assert_eq!(describe_key(old), "c_s=3,c_d=0.7,mode=thesis,features=all");
    }
}
