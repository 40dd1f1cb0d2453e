//! The messages between gaitlab and a worker, one JSON object per line
//! (docs/external-trials.md), as pure functions: no processes here, so every
//! rule is tested on strings.
//!
//! An answer can go wrong in two ways, treated differently:
//! - a [`Fault`]: the line is not JSON, not an object with an `id`, or
//!   answers another request. The stream can no longer be trusted, so the
//!   worker is killed and the trial retried in a fresh one.
//! - an invalid answer: the right id, but the content breaks the contract
//!   (a missing feature, success with a fall time, …). The worker is still
//!   in step and would answer the same again, so the trial is recorded as an
//!   error at once, with the reason.
//!
//! Neither kind of answer reaches the store as data.

use std::collections::{BTreeMap, BTreeSet};

use features::{Context, Failure, FeatureValues, PenaltyMode, TrialOutcome};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::spec::{DeclaredFeature, DeclaredVariable, ExternalBackend};

/// The version this gaitlab speaks; a worker must answer the same.
pub const PROTOCOL_VERSION: u32 = 1;

/// The first line gaitlab sends: what the config declared.
#[derive(Serialize)]
struct Hello<'a> {
    protocol: u32,
    robot: &'a str,
    controller: &'a str,
    parameters: &'a [DeclaredVariable],
    features: &'a [DeclaredFeature],
    contexts: &'a [DeclaredVariable],
    /// s: the trials' duration t_f.
    duration: f64,
}

pub fn hello(backend: &ExternalBackend, duration: f64) -> String {
    let hello = Hello {
        protocol: PROTOCOL_VERSION,
        robot: &backend.robot,
        controller: &backend.controller,
        parameters: &backend.parameters,
        features: &backend.features,
        contexts: &backend.contexts,
        duration,
    };
    serde_json::to_string(&hello).expect("the handshake serialises")
}

/// The worker's answer to the handshake: the names it confirms, or why it refuses.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HelloReply {
    protocol: u32,
    parameters: Option<Vec<String>>,
    features: Option<Vec<String>>,
    contexts: Option<Vec<String>>,
    error: Option<String>,
    /// Free text about the worker, for its log.
    #[allow(dead_code)]
    worker: Option<String>,
}

/// Why a handshake failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HandshakeError {
    /// Not a handshake answer at all.
    #[error("its handshake answer is not valid: {0}")]
    Garbage(String),
    #[error("it speaks protocol version {found}; this gaitlab speaks version {PROTOCOL_VERSION}")]
    Version { found: u32 },
    #[error("it refused the declarations: {0}")]
    Refused(String),
    /// The worker confirmed other names than the config declares.
    #[error("it confirmed other {what} than the config declares (backend.{what}): {detail}")]
    Mismatch { what: &'static str, detail: String },
}

/// Checks the worker's handshake answer against `backend`'s declarations.
pub fn check_hello_reply(line: &str, backend: &ExternalBackend) -> Result<(), HandshakeError> {
    let reply: HelloReply = serde_json::from_str(line)
        .map_err(|e| HandshakeError::Garbage(format!("{e}: `{}`", excerpt(line))))?;
    if reply.protocol != PROTOCOL_VERSION {
        return Err(HandshakeError::Version { found: reply.protocol });
    }
    if let Some(error) = reply.error {
        return Err(HandshakeError::Refused(error));
    }
    let declared = [
        ("parameters", reply.parameters, backend.parameter_names()),
        ("features", reply.features, backend.feature_names()),
        ("contexts", reply.contexts, backend.contexts.iter().map(|c| c.name.as_str()).collect()),
    ];
    for (what, confirmed, declared) in declared {
        let Some(confirmed) = confirmed else {
            return Err(HandshakeError::Garbage(format!(
                "it lacks `{what}`, the list of names it confirms"
            )));
        };
        let confirmed: BTreeSet<&str> = confirmed.iter().map(String::as_str).collect();
        let declared: BTreeSet<&str> = declared.into_iter().collect();
        if confirmed != declared {
            let show = |names: Vec<&&str>| {
                names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
            };
            let mut detail = Vec::new();
            let missing: Vec<_> = declared.difference(&confirmed).collect();
            let extra: Vec<_> = confirmed.difference(&declared).collect();
            if !missing.is_empty() {
                detail.push(format!("not confirmed: {}", show(missing)));
            }
            if !extra.is_empty() {
                detail.push(format!("not declared: {}", show(extra)));
            }
            return Err(HandshakeError::Mismatch { what, detail: detail.join("; ") });
        }
    }
    Ok(())
}

/// One trial request.
#[derive(Serialize)]
struct Request<'a> {
    id: u64,
    params: BTreeMap<&'a str, f64>,
    context: &'a Context,
    duration: f64,
}

/// The request line of trial `id`: the full parameter vector (table order)
/// by name, the context, the duration in seconds.
pub fn request(
    id: u64,
    names: &[&str],
    params: &[f64],
    context: &Context,
    duration: f64,
) -> String {
    let params = names.iter().copied().zip(params.iter().copied()).collect();
    serde_json::to_string(&Request { id, params, context, duration }).expect("requests serialise")
}

/// A line that cannot be trusted as the answer: kill the worker, retry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fault {
    #[error("it printed something that is not a JSON answer ({0})")]
    Garbage(String),
    /// The reason leaves the ids out: they depend on scheduling, and reasons
    /// are stored (results must not depend on the worker count).
    #[error("it answered another request's id")]
    WrongId { expected: u64, found: u64 },
}

/// What a trial's outcome looks like, in answers and in the manual trial's
/// JSON files.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutcome {
    success: bool,
    #[serde(default)]
    failure: Option<Failure>,
    #[serde(default)]
    fall_time: Option<f64>,
    #[serde(default)]
    reason: Option<String>,
    features: BTreeMap<String, Option<f64>>,
}

/// The rules an outcome must follow: the declared features, and the
/// duration and penalty of the experiment's trials.
#[derive(Debug, Clone)]
pub struct Contract {
    pub features: Vec<String>,
    pub duration: f64,
    pub penalty: PenaltyMode,
}

impl Contract {
    /// The outcome of a trial that could not be run (or answered) properly:
    /// every declared feature undefined.
    pub fn error(&self, reason: String) -> TrialOutcome {
        let names: Vec<&str> = self.features.iter().map(String::as_str).collect();
        self.declared_only(TrialOutcome::error(reason, &names, self.duration, self.penalty))
    }

    /// The penalties write `v_mean` and the torque features whatever was
    /// declared; keep only the declared ones, so that every trial of an
    /// external backend has exactly the declared feature rows.
    fn declared_only(&self, mut outcome: TrialOutcome) -> TrialOutcome {
        outcome.penalized.retain(|name, _| self.features.contains(name));
        outcome
    }

    /// The outcome an answer body (the object without `id`) describes, or
    /// why it breaks the contract.
    pub fn outcome(&self, body: Map<String, Value>) -> Result<TrialOutcome, String> {
        if let Some(error) = body.get("error") {
            if body.len() > 1 {
                return Err("an error answer holds only `id` and `error`".to_owned());
            }
            let Value::String(error) = error else {
                return Err("`error` must be a string".to_owned());
            };
            return Ok(self.error(format!("the worker reported an error: {error}")));
        }
        let raw: RawOutcome =
            serde_json::from_value(Value::Object(body)).map_err(|e| e.to_string())?;
        if raw.success && raw.reason.is_some() {
            return Err("a successful trial has no `reason`".to_owned());
        }
        let failure = match (raw.success, raw.failure, raw.fall_time) {
            (true, None, None) => None,
            (true, _, _) => {
                return Err(
                    "a successful trial has no `failure` and no `fall_time` (give null)".to_owned()
                );
            }
            (false, None, _) => {
                return Err(
                    "an unsuccessful trial needs `failure`: \"fall\", \"explosion\" or \"error\""
                        .to_owned(),
                );
            }
            (false, Some(_), None) => {
                return Err("an unsuccessful trial needs `fall_time`, in seconds".to_owned());
            }
            (false, Some(kind), Some(time)) => {
                if !(0.0..=self.duration).contains(&time) {
                    return Err(format!(
                        "fall_time {time:?} is outside [0, {:?}] s, the trial's duration",
                        self.duration
                    ));
                }
                let reason = raw
                    .reason
                    .unwrap_or_else(|| format!("{} (the worker gave no reason)", kind.as_str()));
                Some((kind, time, reason))
            }
        };
        let features = self.features(raw.features)?;
        Ok(self.declared_only(TrialOutcome::new(features, failure, self.duration, self.penalty)))
    }

    /// Exactly the declared features, each a number or null.
    fn features(&self, mut given: BTreeMap<String, Option<f64>>) -> Result<FeatureValues, String> {
        if let Some(unknown) = given.keys().find(|name| !self.features.contains(name)) {
            return Err(format!(
                "unknown feature `{unknown}`; declared: {}",
                self.features.join(", ")
            ));
        }
        let missing: Vec<&str> = self
            .features
            .iter()
            .filter(|name| !given.contains_key(*name))
            .map(String::as_str)
            .collect();
        if !missing.is_empty() {
            return Err(format!(
                "it lacks feature(s) {} (give null for a feature it cannot measure)",
                missing.join(", ")
            ));
        }
        // serde_json reads no NaN or infinity, so every number here is finite.
        Ok(self.features.iter().map(|name| (name.clone(), given.remove(name).flatten())).collect())
    }
}

/// Reads the answer `line` to request `id`: a fault when the line cannot be
/// trusted, else the outcome it describes (an invalid one becomes an error
/// outcome with the reason).
pub fn answer(line: &str, id: u64, contract: &Contract) -> Result<TrialOutcome, Fault> {
    let value: Value = serde_json::from_str(line)
        .map_err(|e| Fault::Garbage(format!("{e}: `{}`", excerpt(line))))?;
    let Value::Object(mut body) = value else {
        return Err(Fault::Garbage(format!("not an object: `{}`", excerpt(line))));
    };
    let found = match body.remove("id") {
        Some(Value::Number(n)) if n.as_u64().is_some() => n.as_u64().expect("checked"),
        _ => return Err(Fault::Garbage(format!("no numeric `id`: `{}`", excerpt(line)))),
    };
    if found != id {
        return Err(Fault::WrongId { expected: id, found });
    }
    Ok(contract
        .outcome(body)
        .unwrap_or_else(|reason| contract.error(format!("invalid answer: {reason}"))))
}

/// The start of `line`, for messages (worker output can be huge).
pub fn excerpt(line: &str) -> String {
    const LIMIT: usize = 80;
    if line.chars().count() <= LIMIT {
        line.to_owned()
    } else {
        format!("{}…", line.chars().take(LIMIT).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::external::spec::tests::backend;

    fn contract() -> Contract {
        Contract {
            features: vec!["effort".into(), "v_mean".into()],
            duration: 4.0,
            penalty: PenaltyMode::TimeScaled,
        }
    }

    fn outcome(line: &str) -> TrialOutcome {
        answer(line, 7, &contract()).unwrap_or_else(|fault| panic!("fault: {fault}"))
    }

    #[test]
    fn the_handshake_sends_the_declarations_and_checks_the_confirmation() {
        let backend = backend();
        let hello: Value = serde_json::from_str(&super::hello(&backend, 2.5)).unwrap();
        assert_eq!(hello["protocol"], 1);
        assert_eq!(hello["parameters"][1]["name"], "lean");
        assert_eq!(hello["features"][0]["direction"], "maximize");
        assert_eq!(hello["duration"], 2.5);
        let ok = r#"{"protocol":1,"parameters":["lean","gain"],"features":["v_mean","effort"],"contexts":["slope"]}"#;
        assert_eq!(check_hello_reply(ok, &backend), Ok(()));
        let missing = ok.replace(r#""v_mean","effort""#, r#""v_mean","speed""#);
        assert_eq!(
            check_hello_reply(&missing, &backend).unwrap_err().to_string(),
            "it confirmed other features than the config declares (backend.features): not confirmed: `effort`; not declared: `speed`"
        );
        assert_eq!(
            check_hello_reply(&ok.replace(":1,", ":2,"), &backend),
            Err(HandshakeError::Version { found: 2 })
        );
        assert_eq!(
            check_hello_reply(r#"{"protocol":1,"error":"no GPU"}"#, &backend),
            Err(HandshakeError::Refused("no GPU".into()))
        );
        assert!(matches!(check_hello_reply("ready!", &backend), Err(HandshakeError::Garbage(_))));
    }

    #[test]
    fn requests_name_every_parameter() {
        let context = Context::from([("slope".to_owned(), 4.0)]);
        let line = request(3, &["gain", "lean"], &[0.1, -2.5], &context, 2.0);
        assert_eq!(
            line,
            r#"{"id":3,"params":{"gain":0.1,"lean":-2.5},"context":{"slope":4.0},"duration":2.0}"#
        );
    }

    #[test]
    fn a_valid_answer_becomes_a_penalized_outcome_with_declared_features_only() {
        let walked = outcome(
            r#"{"id":7,"success":true,"failure":null,"fall_time":null,"features":{"v_mean":0.25,"effort":null}}"#,
        );
        assert!(walked.success);
        assert_eq!(
            walked.features,
            FeatureValues::from([("effort".into(), None), ("v_mean".into(), Some(0.25))])
        );
        let fell = outcome(
            r#"{"id":7,"success":false,"failure":"fall","fall_time":1.0,"reason":"tipped","features":{"v_mean":0.2,"effort":3.0}}"#,
        );
        assert_eq!(
            (fell.failure, fell.fall_time, fell.reason.as_deref()),
            (Some(Failure::Fall), Some(1.0), Some("tipped"))
        );
        // Eq. 5.9: −(1 − 1/4)·1 m/s.
        assert_eq!(fell.penalized["v_mean"], Some(-0.75));
        let fixed = Contract { penalty: PenaltyMode::Fixed, ..contract() };
        let fixed =
            answer(r#"{"id":7,"success":false,"failure":"explosion","fall_time":2,"features":{"v_mean":0.2,"effort":3.0}}"#, 7, &fixed)
                .unwrap();
        // The fixed penalty's torque features were not declared: no rows for them.
        assert_eq!(fixed.penalized.keys().collect::<Vec<_>>(), ["effort", "v_mean"]);
        assert_eq!(fixed.reason.as_deref(), Some("explosion (the worker gave no reason)"));
    }

    #[test]
    fn an_error_answer_is_an_error_trial() {
        let error = outcome(r#"{"id":7,"error":"simulator lost"}"#);
        assert_eq!(error.failure, Some(Failure::Error));
        assert_eq!(error.reason.as_deref(), Some("the worker reported an error: simulator lost"));
        assert_eq!(error.features.len(), 2);
        assert!(error.features.values().all(Option::is_none));
    }

    #[test]
    fn invalid_answers_are_recorded_as_errors_with_the_reason() {
        let cases = [
            (
                r#"{"id":7,"success":true,"features":{"v_mean":0.1}}"#,
                "invalid answer: it lacks feature(s) effort",
            ),
            (
                r#"{"id":7,"success":true,"features":{"v_mean":0.1,"effort":1,"speed":2}}"#,
                "invalid answer: unknown feature `speed`; declared: effort, v_mean",
            ),
            (
                r#"{"id":7,"success":false,"fall_time":1,"features":{}}"#,
                "invalid answer: an unsuccessful trial needs `failure`",
            ),
            (
                r#"{"id":7,"success":false,"failure":"fall","features":{}}"#,
                "invalid answer: an unsuccessful trial needs `fall_time`",
            ),
            (
                r#"{"id":7,"success":false,"failure":"fall","fall_time":9,"features":{}}"#,
                "invalid answer: fall_time 9.0 is outside [0, 4.0] s",
            ),
            (
                r#"{"id":7,"success":true,"fall_time":1,"features":{}}"#,
                "invalid answer: a successful trial has no `failure`",
            ),
            (
                r#"{"id":7,"success":"yes","features":{}}"#,
                "invalid answer: invalid type: string \"yes\", expected a boolean",
            ),
            (
                r#"{"id":7,"success":false,"failure":"slip","fall_time":1,"features":{}}"#,
                "invalid answer: unknown variant `slip`",
            ),
            (
                r#"{"id":7,"success":true,"features":{"v_mean":"fast","effort":1}}"#,
                "invalid answer: invalid type: string \"fast\"",
            ),
            (r#"{"id":7,"sucess":true,"features":{}}"#, "invalid answer: unknown field `sucess`"),
            (
                r#"{"id":7,"error":"x","success":true}"#,
                "invalid answer: an error answer holds only `id` and `error`",
            ),
        ];
        for (line, reason) in cases {
            let outcome = outcome(line);
            assert_eq!(outcome.failure, Some(Failure::Error), "{line}");
            let stored = outcome.reason.unwrap();
            assert!(stored.starts_with(reason), "{line}: {stored}");
            assert!(
                outcome.features.values().all(Option::is_none),
                "malformed values never reach the store"
            );
        }
    }

    #[test]
    fn lines_that_cannot_be_trusted_are_faults() {
        let contract = contract();
        assert!(matches!(answer("Loading model...", 7, &contract), Err(Fault::Garbage(_))));
        assert!(matches!(answer("[1, 2]", 7, &contract), Err(Fault::Garbage(_))));
        assert!(matches!(answer(r#"{"success":true}"#, 7, &contract), Err(Fault::Garbage(_))));
        assert!(matches!(answer(r#"{"id":"7"}"#, 7, &contract), Err(Fault::Garbage(_))));
        assert_eq!(
            answer(r#"{"id":6,"success":true}"#, 7, &contract),
            Err(Fault::WrongId { expected: 7, found: 6 })
        );
        // NaN is not JSON (Python's json.dumps writes it unless allow_nan=False).
        assert!(matches!(
            answer(r#"{"id":7,"success":true,"features":{"v_mean":NaN}}"#, 7, &contract),
            Err(Fault::Garbage(_))
        ));
        assert_eq!(excerpt(&"x".repeat(100)).chars().count(), 81);
    }
}
