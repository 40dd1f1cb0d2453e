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
/// an interrupted trial leaves no half-written file under the real name.
pub struct Recorder {
    path: PathBuf,
    partial: PathBuf,
    out: BufWriter<File>,
    header_written: bool,
}

impl Recorder {
    pub fn create(path: &Path) -> io::Result<Recorder> {
        let partial = path.with_extension("csv.partial");
        let out = BufWriter::new(File::create(&partial)?);
        Ok(Recorder { path: path.to_path_buf(), partial, out, header_written: false })
    }

    /// Flushes and moves the file to its name.
    pub fn finish(mut self) -> io::Result<()> {
        self.out.flush()?;
        std::fs::rename(&self.partial, &self.path)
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
        // A failed write surfaces at `finish` (BufWriter keeps the error).
        let _ = writeln!(self.out, "{}", cells.join(","));
    }
}

fn number(x: f64) -> String {
    format!("{x}")
}
