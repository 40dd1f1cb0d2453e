//! `--record`: the time series of a walk as CSV, one row per control period,
//! for plotting and replay.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use features::{ContactPoint, centre_of_pressure};
use mujoco_rs::mujoco_c::mjtJoint;
use mujoco_rs::prelude::MjtObjBase;

use crate::trial::{Frame, sole_outline};

/// Writes the CSV to `PATH.partial` and renames it when the walk is over, so
/// an interrupted trial leaves no half-written file under the real name; or
/// keeps it in memory for a library caller.
pub struct Recorder {
    sink: Sink,
    header_written: bool,
}

enum Sink {
    File { path: PathBuf, partial: PathBuf, out: BufWriter<File> },
    Memory(Vec<u8>),
}

impl Recorder {
    pub fn create(path: &Path) -> io::Result<Recorder> {
        let partial = path.with_extension("csv.partial");
        let out = BufWriter::new(File::create(&partial)?);
        Ok(Recorder {
            sink: Sink::File { path: path.to_path_buf(), partial, out },
            header_written: false,
        })
    }

    /// The same CSV, kept in memory: read it with [`Recorder::into_csv`].
    pub fn in_memory() -> Recorder {
        Recorder { sink: Sink::Memory(Vec::new()), header_written: false }
    }

    /// Flushes and moves the file to its name (nothing to do in memory).
    pub fn finish(self) -> io::Result<()> {
        match self.sink {
            Sink::File { path, partial, mut out } => {
                out.flush()?;
                std::fs::rename(&partial, &path)
            }
            Sink::Memory(_) => Ok(()),
        }
    }

    /// The CSV text of an [`in_memory`](Recorder::in_memory) recorder (None for a file).
    pub fn into_csv(self) -> Option<String> {
        match self.sink {
            Sink::Memory(bytes) => Some(String::from_utf8(bytes).expect("the CSV is UTF-8")),
            Sink::File { .. } => None,
        }
    }

    pub(crate) fn row(&mut self, frame: &Frame) {
        let Frame { model, data, robot, feet, contact_threshold: threshold } = *frame;
        let hinges: Vec<usize> = (0..model.ffi().njnt as usize)
            .filter(|&j| model.jnt_type()[j] == mjtJoint::mjJNT_HINGE)
            .collect();
        if !self.header_written {
            let mut columns: Vec<String> = [
                "time", "torso_x", "torso_y", "torso_z", "torso_qw", "torso_qx", "torso_qy",
                "torso_qz",
            ]
            .map(String::from)
            .to_vec();
            columns.extend(
                hinges.iter().map(|&j| {
                    model.id_to_name(MjtObjBase::mjOBJ_JOINT, j).unwrap_or("?").to_string()
                }),
            );
            for side in ["left", "right"] {
                columns.extend(["normal_force", "tangential_force"].map(|c| format!("{side}_{c}")));
                columns.extend(
                    (0..4).flat_map(|k| [format!("{side}_sole{k}_x"), format!("{side}_sole{k}_y")]),
                );
            }
            columns.extend(["cop_x", "cop_y"].map(String::from));
            self.write_line(&columns);
            self.header_written = true;
        }
        let torso = robot.torso;
        let mut values: Vec<String> = std::iter::once(data.time())
            .chain(data.xpos()[torso])
            .chain(data.xquat()[torso])
            .chain(hinges.iter().map(|&j| data.qpos()[model.jnt_qposadr()[j] as usize]))
            .map(number)
            .collect();
        for (side, points) in feet.iter().enumerate() {
            let sum = |f: fn(&ContactPoint) -> f64| points.iter().map(f).sum::<f64>();
            values.push(number(sum(|p| p.normal)));
            values.push(number(sum(|p| p.tangential)));
            values.extend(
                sole_outline(data, robot, side).iter().flat_map(|c| [number(c[0]), number(c[1])]),
            );
        }
        match centre_of_pressure([&feet[0], &feet[1]], threshold) {
            Some([x, y]) => values.extend([number(x), number(y)]),
            None => values.extend([String::new(), String::new()]),
        }
        self.write_line(&values);
    }

    fn write_line(&mut self, cells: &[String]) {
        let line = cells.join(",");
        match &mut self.sink {
            // A failed write surfaces at `finish` (BufWriter keeps the error).
            Sink::File { out, .. } => {
                let _ = writeln!(out, "{line}");
            }
            Sink::Memory(bytes) => {
                bytes.extend_from_slice(line.as_bytes());
                bytes.push(b'\n');
            }
        }
    }
}

fn number(x: f64) -> String {
    format!("{x}")
}
