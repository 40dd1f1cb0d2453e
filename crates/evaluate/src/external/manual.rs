//! [`ManualTrial`]: trials run by a person, for a robot without a software
//! link. It prints the parameter set to run and asks the operator for the
//! measured outcome, feature by feature, or for a JSON file holding it (the
//! body of a worker's answer: docs/external-trials.md). What the operator
//! gives is checked by the same contract as a worker's answer.
//!
//! It is an [`Evaluator`] (one trial at a time), so any command that takes
//! an evaluator (adaptation above all) runs with an operator in the loop.

use std::io::{BufRead, Write};
use std::path::Path;
use std::sync::Mutex;

use features::{Context, Failure, TrialOutcome};
use serde_json::{Map, Value};

use super::protocol::Contract;
use sim::TrialSettings;

use crate::{Evaluator, Stopped, TrialResult, TrialSetup};

/// The context variable that keeps an operator's trials (the physical
/// robot's, typed in) apart from the backend's at the same unknown value:
/// `operator=1, slope=3` is not `slope=3`.
pub const OPERATOR: &str = "operator";

/// A name and its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Named {
    pub name: String,
    pub unit: String,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManualError {
    #[error(
        "the operator's input ended before the trial's outcome was complete; nothing of it is stored"
    )]
    Closed,
    #[error("cannot talk to the operator: {0}")]
    Io(String),
}

pub struct ManualTrial<R, W> {
    io: Mutex<(R, W)>,
    parameters: Vec<Named>,
    features: Vec<Named>,
    contract: Contract,
}

impl<R: BufRead + Send, W: Write + Send> ManualTrial<R, W> {
    /// `parameters` in table order (full parameter vectors follow it).
    pub fn new(
        parameters: Vec<Named>,
        features: Vec<Named>,
        trial: &TrialSettings,
        input: R,
        output: W,
    ) -> Self {
        let contract = Contract {
            features: features.iter().map(|f| f.name.clone()).collect(),
            duration: trial.duration,
            penalty: trial.penalty,
        };
        ManualTrial { io: Mutex::new((input, output)), parameters, features, contract }
    }

    /// For the trials of `setup`: its controller's parameters, and the
    /// features its backend declares (the built-in catalog for MuJoCo).
    pub fn for_setup(setup: &TrialSetup, input: R, output: W) -> Self {
        let parameters = setup
            .controller
            .params()
            .iter()
            .map(|p| Named { name: p.id.to_owned(), unit: p.unit.to_owned() })
            .collect();
        let features = setup
            .catalog()
            .iter()
            .map(|f| Named { name: f.name.to_owned(), unit: f.unit.to_owned() })
            .collect();
        ManualTrial::new(parameters, features, &setup.trial, input, output)
    }

    pub fn into_inner(self) -> (R, W) {
        self.io.into_inner().unwrap_or_else(|p| p.into_inner())
    }

    /// Shows one trial to run and reads its outcome.
    pub fn ask(&self, params: &[f64], context: &Context) -> Result<TrialOutcome, ManualError> {
        let mut io = self.io.lock().unwrap_or_else(|p| p.into_inner());
        let (input, output) = &mut *io;
        let mut dialog = Dialog { input, output };
        dialog.show_trial(&self.parameters, params, context, self.contract.duration)?;
        loop {
            let body = match dialog
                .ask("walked the whole trial? [y/n, or the path of a JSON file]: ", parse_walked)?
            {
                Walked::File(path) => match read_body(&path) {
                    Ok(body) => body,
                    Err(message) => {
                        dialog.say(&format!("  {message}"))?;
                        continue;
                    }
                },
                Walked::Yes => self.typed_body(&mut dialog, true)?,
                Walked::No => self.typed_body(&mut dialog, false)?,
            };
            match self.contract.outcome(body) {
                Ok(outcome) => return Ok(outcome),
                Err(message) => dialog.say(&format!("  not accepted: {message}; again:"))?,
            }
        }
    }

    /// The answer body from typed values.
    fn typed_body<I: BufRead, O: Write>(
        &self,
        dialog: &mut Dialog<I, O>,
        success: bool,
    ) -> Result<Map<String, Value>, ManualError> {
        let mut body = Map::new();
        body.insert("success".into(), Value::Bool(success));
        if !success {
            let failure = dialog
                .ask("how did it end? [fall/explosion/error, blank = fall]: ", parse_failure)?;
            body.insert("failure".into(), Value::String(failure.as_str().to_owned()));
            let duration = self.contract.duration;
            let time = dialog.ask(
                &format!("when did it end, s from the start (0 to {duration}): "),
                |text| {
                    parse_number(text).and_then(|t| {
                        if (0.0..=duration).contains(&t) {
                            Ok(t)
                        } else {
                            Err(format!("{t} is outside 0 to {duration} s"))
                        }
                    })
                },
            )?;
            body.insert("fall_time".into(), Value::from(time));
            let reason = dialog.ask("what happened (optional): ", |text| Ok(text.to_owned()))?;
            if !reason.is_empty() {
                body.insert("reason".into(), Value::String(reason));
            }
        }
        let mut features = Map::new();
        for feature in &self.features {
            let unit =
                if feature.unit.is_empty() { String::new() } else { format!("{}, ", feature.unit) };
            let prompt = format!("{} ({unit}blank = not measured): ", feature.name);
            let value = dialog.ask(&prompt, |text| {
                if text.is_empty() { Ok(None) } else { parse_number(text).map(Some) }
            })?;
            features.insert(feature.name.clone(), value.map_or(Value::Null, Value::from));
        }
        body.insert("features".into(), Value::Object(features));
        Ok(body)
    }
}

impl<R: BufRead + Send, W: Write + Send> Evaluator for ManualTrial<R, W> {
    /// [`Stopped`] when the operator's input ends: the batch is not
    /// returned, so none of it is stored (as with Ctrl-C), and the command
    /// can be rerun.
    fn evaluate(
        &self,
        batch: &[Vec<f64>],
        context: &Context,
        on_done: &(dyn Fn(&TrialResult) + Sync),
    ) -> Result<Vec<TrialResult>, Stopped> {
        batch
            .iter()
            .map(|params| {
                let started = std::time::Instant::now();
                let outcome =
                    self.ask(params, context).map_err(|error| Stopped(error.to_string()))?;
                let result = TrialResult { outcome, wall_time: started.elapsed().as_secs_f64() };
                on_done(&result);
                Ok(result)
            })
            .collect()
    }

    fn workers(&self) -> usize {
        1
    }

    fn by_operator(&self) -> bool {
        true
    }
}

enum Walked {
    Yes,
    No,
    File(String),
}

fn parse_walked(text: &str) -> Result<Walked, String> {
    match text.to_ascii_lowercase().as_str() {
        "y" | "yes" => Ok(Walked::Yes),
        "n" | "no" => Ok(Walked::No),
        _ if text.ends_with(".json") || Path::new(text).is_file() => {
            Ok(Walked::File(text.to_owned()))
        }
        _ => Err(format!("`{text}`: answer y, n, or the path of a JSON file")),
    }
}

fn parse_failure(text: &str) -> Result<Failure, String> {
    match text {
        "" => Ok(Failure::Fall),
        _ => text.parse().map_err(|_| format!("`{text}`: answer fall, explosion or error")),
    }
}

fn parse_number(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        _ => Err(format!("`{text}` is not a number")),
    }
}

/// The body of an answer in a file (an `id`, if copied from a worker, is ignored).
fn read_body(path: &str) -> Result<Map<String, Value>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    match serde_json::from_str::<Value>(&text) {
        Ok(Value::Object(mut body)) => {
            body.remove("id");
            Ok(body)
        }
        Ok(_) => Err(format!("{path} does not hold a JSON object")),
        Err(e) => Err(format!("{path} is not JSON: {e}")),
    }
}

struct Dialog<'a, I, O> {
    input: &'a mut I,
    output: &'a mut O,
}

impl<I: BufRead, O: Write> Dialog<'_, I, O> {
    fn say(&mut self, text: &str) -> Result<(), ManualError> {
        writeln!(self.output, "{text}")
            .and_then(|()| self.output.flush())
            .map_err(|e| ManualError::Io(e.to_string()))
    }

    fn show_trial(
        &mut self,
        parameters: &[Named],
        values: &[f64],
        context: &Context,
        duration: f64,
    ) -> Result<(), ManualError> {
        // The terrain the operator is told; `operator = 1` only files the trial.
        let mut terrain = context.clone();
        terrain.remove(OPERATOR);
        self.say(&format!(
            "\n== a trial to run on the robot: {duration} s, context {}",
            features::context_label(&terrain)
        ))?;
        let width = parameters.iter().map(|p| p.name.len()).max().unwrap_or(0);
        for (parameter, value) in parameters.iter().zip(values) {
            self.say(&format!("  {:width$}  {value}  {}", parameter.name, parameter.unit))?;
        }
        self.say("Run it, then give the measured outcome.")
    }

    /// Asks until `parse` accepts the (trimmed) line.
    fn ask<T>(
        &mut self,
        prompt: &str,
        parse: impl Fn(&str) -> Result<T, String>,
    ) -> Result<T, ManualError> {
        loop {
            write!(self.output, "{prompt}")
                .and_then(|()| self.output.flush())
                .map_err(|e| ManualError::Io(e.to_string()))?;
            let mut line = String::new();
            if self.input.read_line(&mut line).map_err(|e| ManualError::Io(e.to_string()))? == 0 {
                // End the prompt's line: the error that follows gets its own.
                let _ = writeln!(self.output);
                return Err(ManualError::Closed);
            }
            match parse(line.trim()) {
                Ok(value) => return Ok(value),
                Err(message) => self.say(&format!("  {message}"))?,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use features::{Failure, PenaltyMode};

    fn manual(input: &str) -> ManualTrial<&[u8], Vec<u8>> {
        let named = |name: &str, unit: &str| Named { name: name.into(), unit: unit.into() };
        let trial = TrialSettings {
            duration: 10.0,
            control_period: 0.008,
            penalty: PenaltyMode::TimeScaled,
            ..TrialSettings::default()
        };
        ManualTrial::new(
            vec![named("gain", "1"), named("lean", "deg")],
            vec![named("v_mean", "m/s"), named("effort", "")],
            &trial,
            input.as_bytes(),
            Vec::new(),
        )
    }

    fn slope() -> Context {
        Context::from([("slope".to_owned(), 4.0)])
    }

    #[test]
    fn shows_the_parameters_and_reads_a_walk() {
        let trial = manual("y\n0.25\n\n");
        let outcome = trial.ask(&[1.5, -2.0], &slope()).unwrap();
        assert!(outcome.success);
        assert_eq!(outcome.features["v_mean"], Some(0.25));
        assert_eq!(outcome.features["effort"], None, "blank = not measured");
        let shown = String::from_utf8(trial.into_inner().1).unwrap();
        assert!(shown.contains("context slope=4"), "{shown}");
        assert!(shown.contains("  gain  1.5  1\n  lean  -2  deg\n"), "{shown}");
    }

    #[test]
    fn asks_again_after_a_typo_and_reads_a_fall() {
        // "maybe" and "fast" and "12" are refused, each asked again.
        let trial = manual("maybe\nn\nslip\n\n12\n2.5\nfell backwards\nfast\n0.1\n3\n");
        let outcome = trial.ask(&[1.0, 0.0], &slope()).unwrap();
        assert_eq!((outcome.failure, outcome.fall_time), (Some(Failure::Fall), Some(2.5)));
        assert_eq!(outcome.reason.as_deref(), Some("fell backwards"));
        assert_eq!(outcome.features["effort"], Some(3.0));
        // Time-scaled penalty: −(1 − 2.5/10) m/s.
        assert_eq!(outcome.penalized["v_mean"], Some(-0.75));
        let shown = String::from_utf8(trial.into_inner().1).unwrap();
        for refusal in [
            "`maybe`: answer y, n",
            "`slip`: answer fall",
            "12 is outside 0 to 10 s",
            "`fast` is not a number",
        ] {
            assert!(shown.contains(refusal), "{refusal}: {shown}");
        }
    }

    #[test]
    fn reads_a_json_file_checked_like_a_worker_answer() {
        let dir = std::env::temp_dir().join(format!("gaitlab-manual-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (bad, good) = (dir.join("bad.json"), dir.join("good.json"));
        std::fs::write(&bad, r#"{"success": true, "features": {"v_mean": 0.2}}"#).unwrap();
        std::fs::write(
            &good,
            r#"{"id": 3, "success": true, "features": {"v_mean": 0.2, "effort": 1.0}}"#,
        )
        .unwrap();
        let input = format!("{}\n{}\n", bad.display(), good.display());
        let trial = manual(&input);
        let outcome = trial.ask(&[1.0, 0.0], &slope()).unwrap();
        assert_eq!(outcome.features["effort"], Some(1.0));
        let shown = String::from_utf8(trial.into_inner().1).unwrap();
        assert!(shown.contains("not accepted: it lacks feature(s) effort"), "{shown}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn ended_input_is_an_error_not_an_outcome() {
        assert_eq!(manual("y\n0.3\n").ask(&[1.0, 0.0], &slope()), Err(ManualError::Closed));
    }

    #[test]
    fn evaluates_batches_in_order() {
        let trial = manual("y\n0.1\n1\ny\n0.2\n2\n");
        let results = trial.evaluate(&[vec![1.0, 0.0], vec![2.0, 0.0]], &slope(), &|_| {}).unwrap();
        let speeds: Vec<_> = results.iter().map(|r| r.outcome.features["v_mean"]).collect();
        assert_eq!(speeds, [Some(0.1), Some(0.2)]);
        assert_eq!(trial.workers(), 1);
    }
}
