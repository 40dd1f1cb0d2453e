//! The context θ as a key of the sensitivity dataset: the values of one or
//! more context variables (a slope; a height and a mass), in the dataset's
//! order of variables (the caller names them).

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

use serde::{Deserialize, Serialize};

/// The most context variables a point may have (the thesis's perspectives
/// name two: height × mass, slope × friction).
pub const MAX_VARIABLES: usize = 4;

/// One tested context θ of Θ_s: a point of up to [`MAX_VARIABLES`] values.
///
/// The algorithms compare, order and copy context keys; only the estimate
/// between the samples (one variable) and the feedback's neighbours look at
/// the values inside. Serialized as a number for one variable, a list of
/// numbers for several.
#[derive(Debug, Clone, Copy)]
pub struct ContextKey {
    values: [f64; MAX_VARIABLES],
    len: u8,
}

impl ContextKey {
    /// The key of a one-variable context; −0 and +0 are the same context.
    pub fn new(value: f64) -> Self {
        ContextKey::point(&[value])
    }

    /// The key of a point (its values in the dataset's order of variables).
    ///
    /// # Panics
    /// With no value or more than [`MAX_VARIABLES`]: callers check the
    /// number of variables where it comes from (a store, a command line).
    pub fn point(values: &[f64]) -> Self {
        assert!(
            (1..=MAX_VARIABLES).contains(&values.len()),
            "a context has 1 to {MAX_VARIABLES} variables, not {}",
            values.len()
        );
        let mut key = ContextKey { values: [0.0; MAX_VARIABLES], len: values.len() as u8 };
        for (slot, value) in key.values.iter_mut().zip(values) {
            // Adding +0 turns −0 into +0, so that total ordering (below)
            // does not tell them apart.
            *slot = value + 0.0;
        }
        key
    }

    /// The values, one per variable.
    pub fn values(&self) -> &[f64] {
        &self.values[..self.len as usize]
    }

    /// The value of a one-variable context; `None` for a point of several.
    pub fn scalar(self) -> Option<f64> {
        (self.len == 1).then_some(self.values[0])
    }

    /// A number that tells contexts apart, for seeding per-context streams:
    /// for one variable, its value's bits (what seeded them before points
    /// of several variables existed).
    pub fn stream(self) -> u64 {
        let (first, rest) = self.values().split_first().expect("a context has a value");
        rest.iter().fold(first.to_bits(), |acc, v| acc.rotate_left(17) ^ v.to_bits())
    }
}

impl From<f64> for ContextKey {
    fn from(value: f64) -> Self {
        ContextKey::new(value)
    }
}

// Total ordering, value by value, so that keys can be sorted and compared
// for equality; the dataset rejects non-finite contexts, where it would matter.
impl Ord for ContextKey {
    fn cmp(&self, other: &Self) -> Ordering {
        let mut by_value = self.values().iter().zip(other.values()).map(|(a, b)| a.total_cmp(b));
        by_value.find(|o| o.is_ne()).unwrap_or(Ordering::Equal).then(self.len.cmp(&other.len))
    }
}

impl PartialOrd for ContextKey {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for ContextKey {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for ContextKey {}

impl Hash for ContextKey {
    fn hash<H: Hasher>(&self, state: &mut H) {
        for value in self.values() {
            value.to_bits().hash(state);
        }
    }
}

/// `3` for one variable, `(1.75, 76.5)` for several.
impl fmt::Display for ContextKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.scalar() {
            Some(value) => write!(f, "{value}"),
            None => {
                let values: Vec<String> = self.values().iter().map(f64::to_string).collect();
                write!(f, "({})", values.join(", "))
            }
        }
    }
}

/// How a key is written: a number, or a list of numbers.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum Written {
    One(f64),
    Several(Vec<f64>),
}

impl Serialize for ContextKey {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self.scalar() {
            Some(value) => Written::One(value),
            None => Written::Several(self.values().to_vec()),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for ContextKey {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        match Written::deserialize(deserializer)? {
            Written::One(value) => Ok(ContextKey::new(value)),
            Written::Several(values) if (1..=MAX_VARIABLES).contains(&values.len()) => {
                Ok(ContextKey::point(&values))
            }
            Written::Several(values) => Err(serde::de::Error::custom(format!(
                "a context has 1 to {MAX_VARIABLES} values, not {}",
                values.len()
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_are_one_context_and_keys_order_by_value() {
        assert_eq!(ContextKey::new(-0.0), ContextKey::new(0.0));
        let mut keys = [ContextKey::new(0.5), ContextKey::new(-1.0), ContextKey::new(0.1)];
        keys.sort();
        assert_eq!(keys.iter().map(|k| k.scalar().unwrap()).collect::<Vec<_>>(), [-1.0, 0.1, 0.5]);
        assert_eq!(serde_json::to_string(&ContextKey::new(0.25)).unwrap(), "0.25");
        let parsed: ContextKey = serde_json::from_str("-0.0").unwrap();
        assert!(parsed.scalar().unwrap().is_sign_positive());
        assert_eq!(ContextKey::new(3.0).stream(), 3.0f64.to_bits());
    }

    #[test]
    fn points_order_by_their_first_value_then_the_next() {
        let mut keys = [
            ContextKey::point(&[1.75, 61.25]),
            ContextKey::point(&[1.6, 76.8]),
            ContextKey::point(&[1.6, 51.2]),
        ];
        keys.sort();
        assert_eq!(keys[0].values(), [1.6, 51.2]);
        assert_eq!(keys[2].values(), [1.75, 61.25]);
        assert_eq!(keys[0].scalar(), None);
        assert_eq!(keys[0].to_string(), "(1.6, 51.2)");
        let text = serde_json::to_string(&keys[1]).unwrap();
        assert_eq!(text, "[1.6,76.8]");
        assert_eq!(serde_json::from_str::<ContextKey>(&text).unwrap(), keys[1]);
        assert_ne!(keys[0].stream(), keys[1].stream());
        assert!(serde_json::from_str::<ContextKey>("[1,2,3,4,5]").is_err());
    }
}
