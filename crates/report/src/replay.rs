//! The replays' data for the page's renderer: checked, rounded and written
//! as one JSON array.

use crate::ReportError;
use crate::data::{Replay, ReplayGeom};

/// Positions to 0.1 mm and quaternions to 1e-4 are finer than a screen
/// pixel; rounding keeps a 20-s walk's data in the hundreds of kilobytes.
const DIGITS: f64 = 1e4;

fn round(x: f64) -> f64 {
    (x * DIGITS).round() / DIGITS
}

/// The page's JSON for `replays` (deterministic: same input, same text).
pub(crate) fn json(replays: &[Replay]) -> Result<String, ReportError> {
    let checked: Vec<Replay> =
        replays.iter().map(|r| check(r).map(|()| rounded(r))).collect::<Result<_, _>>()?;
    serde_json::to_string(&checked)
        .map_err(|e| ReportError::Replay { title: "(all)".into(), message: e.to_string() })
}

/// What the renderer relies on: consistent indexes and finite numbers.
fn check(replay: &Replay) -> Result<(), ReportError> {
    let fail = |message: String| Err(ReportError::Replay { title: replay.title.clone(), message });
    let bodies = replay.bodies.len();
    if replay.times.is_empty() {
        return fail("no frame".into());
    }
    if replay.times.len() != replay.poses.len() {
        return fail(format!(
            "{} times but {} frames of poses",
            replay.times.len(),
            replay.poses.len()
        ));
    }
    if replay.follow >= bodies {
        return fail(format!(
            "the followed body {} is not one of the {bodies} bodies",
            replay.follow
        ));
    }
    if let Some((i, frame)) = replay.poses.iter().enumerate().find(|(_, f)| f.len() != bodies) {
        return fail(format!("frame {i} has {} body poses, expected {bodies}", frame.len()));
    }
    if let Some(g) = replay.geoms.iter().position(|g| g.body.is_some_and(|b| b >= bodies)) {
        return fail(format!(
            "geom {g} is on body {:?}, beyond the {bodies} bodies",
            replay.geoms[g].body
        ));
    }
    let finite = replay
        .times
        .iter()
        .chain(replay.poses.iter().flatten().flatten())
        .chain(&replay.gravity)
        .all(|x| x.is_finite())
        && replay
            .geoms
            .iter()
            .all(|g| g.size.iter().chain(&g.pos).chain(&g.quat).all(|x| x.is_finite()));
    if !finite {
        return fail("a non-finite number in the recorded poses or shapes".into());
    }
    if replay.times.windows(2).any(|w| w[1] < w[0]) {
        return fail("frame times go backwards".into());
    }
    Ok(())
}

fn rounded(replay: &Replay) -> Replay {
    Replay {
        times: replay.times.iter().map(|&t| round(t)).collect(),
        poses: replay
            .poses
            .iter()
            .map(|frame| frame.iter().map(|pose| pose.map(round)).collect())
            .collect(),
        geoms: replay
            .geoms
            .iter()
            .map(|g| ReplayGeom {
                size: g.size.map(round),
                pos: g.pos.map(round),
                quat: g.quat.map(round),
                ..g.clone()
            })
            .collect(),
        ..replay.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::ReplayShape;

    fn replay() -> Replay {
        Replay {
            title: "t".into(),
            outcome: "walked".into(),
            gravity: [0.0, 0.0, -9.81],
            bodies: vec!["torso".into()],
            follow: 0,
            geoms: vec![ReplayGeom {
                body: Some(0),
                shape: ReplayShape::Box,
                size: [0.1, 0.1, 0.1],
                pos: [0.0; 3],
                quat: [1.0, 0.0, 0.0, 0.0],
                rgba: [1.0, 0.5, 0.5, 1.0],
            }],
            times: vec![0.0, 0.032],
            poses: vec![
                vec![[0.0, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0]],
                vec![[0.0123456, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0]],
            ],
        }
    }

    #[test]
    fn numbers_are_rounded_and_shapes_named() {
        let text = json(&[replay()]).unwrap();
        assert!(text.contains("0.0123,"), "{text}");
        assert!(text.contains("\"shape\":\"box\""), "{text}");
        assert!(text.starts_with('['));
    }

    #[test]
    fn inconsistent_replays_are_refused_with_the_reason() {
        let mut bad = replay();
        bad.poses[1].clear();
        let message = json(&[bad]).unwrap_err().to_string();
        assert!(message.contains("frame 1 has 0 body poses, expected 1"), "{message}");
        let mut bad = replay();
        bad.geoms[0].body = Some(3);
        assert!(json(&[bad]).unwrap_err().to_string().contains("geom 0 is on body"));
        let mut bad = replay();
        bad.poses[0][0][0] = f64::NAN;
        assert!(json(&[bad]).unwrap_err().to_string().contains("non-finite"));
        let mut bad = replay();
        bad.follow = 1;
        assert!(json(&[bad]).is_err());
    }
}
