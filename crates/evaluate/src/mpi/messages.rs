//! The messages between rank 0 and the workers, as bytes.
//!
//! Rank 0 sends [`Order`]s (a trial to run, or stop); a worker answers each
//! trial with a [`Reply`]. The encoding is a plain little-endian layout
//! written by hand rather than JSON because it must carry every f64 bit for
//! bit (NaN payloads and infinities included: JSON has neither), which is
//! what makes an MPI store identical to a local one.

use std::fmt;

use features::{Context, Failure, FeatureValues, TrialOutcome};

use crate::TrialResult;

const JOB: u8 = 1;
const STOP: u8 = 2;
const REPLY: u8 = 3;

/// What rank 0 tells a worker.
#[derive(Debug, Clone, PartialEq)]
pub enum Order {
    /// Run one trial; `index` is its place in the batch.
    Job { index: u64, params: Vec<f64>, context: Context },
    /// The command is done: leave the worker loop.
    Stop,
}

/// A worker's answer to [`Order::Job`] `index`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reply {
    pub index: u64,
    pub result: TrialResult,
}

/// Bytes that are not a message of this protocol (a bug, or two gaitlab
/// builds of different versions in one job).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodeError(String);

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "malformed MPI message: {}", self.0)
    }
}

impl std::error::Error for DecodeError {}

impl Order {
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Writer::default();
        match self {
            Order::Job { index, params, context } => {
                out.u8(JOB);
                out.u64(*index);
                out.len(params.len());
                params.iter().for_each(|&value| out.f64(value));
                out.len(context.len());
                for (name, &value) in context {
                    out.str(name);
                    out.f64(value);
                }
            }
            Order::Stop => out.u8(STOP),
        }
        out.0
    }

    pub fn decode(bytes: &[u8]) -> Result<Order, DecodeError> {
        let mut input = Reader { bytes, at: 0 };
        let order = match input.u8()? {
            JOB => {
                let index = input.u64()?;
                let params = (0..input.len()?).map(|_| input.f64()).collect::<Result<_, _>>()?;
                let context = (0..input.len()?)
                    .map(|_| Ok((input.str()?, input.f64()?)))
                    .collect::<Result<_, _>>()?;
                Order::Job { index, params, context }
            }
            STOP => Order::Stop,
            kind => return Err(DecodeError(format!("unknown order kind {kind}"))),
        };
        input.end()?;
        Ok(order)
    }
}

impl Reply {
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Writer::default();
        out.u8(REPLY);
        out.u64(self.index);
        out.f64(self.result.wall_time);
        let outcome = &self.result.outcome;
        out.u8(outcome.success as u8);
        out.u8(match outcome.failure {
            None => 0,
            Some(Failure::Fall) => 1,
            Some(Failure::Explosion) => 2,
            Some(Failure::Error) => 3,
        });
        out.option(outcome.reason.as_deref(), Writer::str);
        out.option(outcome.fall_time, Writer::f64);
        out.f64(outcome.duration);
        out.features(&outcome.features);
        out.features(&outcome.penalized);
        out.0
    }

    pub fn decode(bytes: &[u8]) -> Result<Reply, DecodeError> {
        let mut input = Reader { bytes, at: 0 };
        match input.u8()? {
            REPLY => {}
            kind => return Err(DecodeError(format!("expected a reply, got message kind {kind}"))),
        }
        let index = input.u64()?;
        let wall_time = input.f64()?;
        let success = match input.u8()? {
            0 => false,
            1 => true,
            other => return Err(DecodeError(format!("success flag {other}"))),
        };
        let failure = match input.u8()? {
            0 => None,
            1 => Some(Failure::Fall),
            2 => Some(Failure::Explosion),
            3 => Some(Failure::Error),
            other => return Err(DecodeError(format!("failure kind {other}"))),
        };
        let reason = input.option(Reader::str)?;
        let fall_time = input.option(Reader::f64)?;
        let duration = input.f64()?;
        let features = input.features()?;
        let penalized = input.features()?;
        input.end()?;
        // Built field by field (not through TrialOutcome::new) so that the
        // outcome is the worker's exactly, not recomputed here.
        let outcome =
            TrialOutcome { success, failure, reason, fall_time, duration, features, penalized };
        Ok(Reply { index, result: TrialResult { outcome, wall_time } })
    }
}

#[derive(Default)]
struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, value: u8) {
        self.0.push(value);
    }
    fn u64(&mut self, value: u64) {
        self.0.extend_from_slice(&value.to_le_bytes());
    }
    fn len(&mut self, len: usize) {
        self.u64(len as u64);
    }
    fn f64(&mut self, value: f64) {
        self.u64(value.to_bits());
    }
    fn str(&mut self, text: &str) {
        self.len(text.len());
        self.0.extend_from_slice(text.as_bytes());
    }
    fn option<T>(&mut self, value: Option<T>, write: fn(&mut Self, T)) {
        match value {
            None => self.u8(0),
            Some(value) => {
                self.u8(1);
                write(self, value);
            }
        }
    }
    fn features(&mut self, values: &FeatureValues) {
        self.len(values.len());
        for (name, &value) in values {
            self.str(name);
            self.option(value, Writer::f64);
        }
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], DecodeError> {
        let end = self.at.checked_add(n).filter(|&end| end <= self.bytes.len());
        let end = end.ok_or_else(|| {
            DecodeError(format!("truncated at byte {} of {}", self.at, self.bytes.len()))
        })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }
    fn u8(&mut self) -> Result<u8, DecodeError> {
        Ok(self.take(1)?[0])
    }
    fn u64(&mut self) -> Result<u64, DecodeError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn len(&mut self) -> Result<usize, DecodeError> {
        let len = self.u64()?;
        // A length longer than what is left is corruption; checking it here
        // keeps a bad length from allocating before `take` fails.
        usize::try_from(len).ok().filter(|&len| len <= self.bytes.len() - self.at).ok_or_else(
            || DecodeError(format!("length {len} at byte {} exceeds the message", self.at - 8)),
        )
    }
    fn f64(&mut self) -> Result<f64, DecodeError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn str(&mut self) -> Result<String, DecodeError> {
        let len = self.len()?;
        String::from_utf8(self.take(len)?.to_vec())
            .map_err(|e| DecodeError(format!("text is not UTF-8: {e}")))
    }
    fn option<T>(
        &mut self,
        read: fn(&mut Self) -> Result<T, DecodeError>,
    ) -> Result<Option<T>, DecodeError> {
        match self.u8()? {
            0 => Ok(None),
            1 => read(self).map(Some),
            other => Err(DecodeError(format!("option flag {other}"))),
        }
    }
    fn features(&mut self) -> Result<FeatureValues, DecodeError> {
        (0..self.len()?).map(|_| Ok((self.str()?, self.option(Reader::f64)?))).collect()
    }
    fn end(&self) -> Result<(), DecodeError> {
        match self.bytes.len() - self.at {
            0 => Ok(()),
            extra => Err(DecodeError(format!("{extra} trailing bytes"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use features::PenaltyMode;

    fn bits(values: &FeatureValues) -> Vec<(String, Option<u64>)> {
        values.iter().map(|(k, v)| (k.clone(), v.map(f64::to_bits))).collect()
    }

    #[test]
    fn orders_round_trip() {
        let job = Order::Job {
            index: 41,
            params: vec![0.1, -0.0, 1e-300, f64::MAX],
            context: [("slope".to_owned(), -2.5), ("friction".to_owned(), 0.8)].into(),
        };
        assert_eq!(Order::decode(&job.encode()), Ok(job));
        assert_eq!(Order::decode(&Order::Stop.encode()), Ok(Order::Stop));
    }

    #[test]
    fn replies_keep_every_bit_of_every_float() {
        let features: FeatureValues = [
            ("v_mean".to_owned(), Some(0.1 + 0.2)),
            ("tau_mean".to_owned(), Some(f64::NAN)),
            ("fr_left".to_owned(), Some(f64::INFINITY)),
            ("cop_distance".to_owned(), None),
        ]
        .into();
        let fall = Some((Failure::Explosion, 0.123456789, "BADQACC at t = 0.12 s: é".to_owned()));
        let outcome = TrialOutcome::new(features, fall, 20.0, PenaltyMode::Fixed);
        let reply = Reply { index: u64::MAX, result: TrialResult { outcome, wall_time: 0.75 } };
        let back = Reply::decode(&reply.encode()).unwrap();
        let (sent, got) = (&reply.result.outcome, &back.result.outcome);
        // NaN != NaN, so compare the bits of the features and the rest with ==.
        assert_eq!(bits(&got.features), bits(&sent.features));
        assert_eq!(bits(&got.penalized), bits(&sent.penalized));
        assert!(got.features["tau_mean"].unwrap().is_nan());
        let without_features = |o: &TrialOutcome| TrialOutcome {
            features: [].into(),
            penalized: [].into(),
            ..o.clone()
        };
        assert_eq!(without_features(got), without_features(sent));
        assert_eq!((back.index, back.result.wall_time), (u64::MAX, 0.75));
    }

    #[test]
    fn corrupt_messages_are_refused() {
        let job =
            Order::Job { index: 1, params: vec![1.0], context: [("slope".to_owned(), 1.0)].into() }
                .encode();
        let mut long = job.clone();
        long.push(0);
        let mut huge_length = job.clone();
        huge_length[9] = 0xff; // the parameter count
        for (bytes, expected) in [
            (&job[..job.len() - 1], "truncated"),
            (&long[..], "1 trailing bytes"),
            (&huge_length[..], "exceeds the message"),
            (&[9][..], "unknown order kind 9"),
            (&[][..], "truncated at byte 0 of 0"),
        ] {
            let error = Order::decode(bytes).unwrap_err().to_string();
            assert!(error.contains(expected), "{error} should say {expected}");
        }
        // A reply is not an order and vice versa.
        assert!(Reply::decode(&job).unwrap_err().to_string().contains("expected a reply"));
        assert!(Order::decode(&[REPLY]).is_err());
    }
}
