//! `cargo bench -p sim --bench wbc`: the whole-body controller on icub with
//! its default parameters — its QP (size, iterations and solve time per
//! control step), the cost of a 20-s trial against the zmp controller's
//! (one thread, same run: the ratio is what compares across machines), the
//! walk on every floor friction of `configs/icub-friction.toml`, and the
//! same trial twice (determinism).

use std::sync::{Arc, Mutex};
use std::time::Instant;

use control::wbc::{QpStats, Wbc, WbcKind};
use control::{Body, Command, Controller, ControllerKind, Dynamics, Observation, ParamSpec, Role};
use features::{Context, TrialOutcome};
use sim::{Robot, TrialSettings, run_trial};

/// The registered `wbc`, keeping its QP statistics where the bench sees them.
struct Measured(Arc<Mutex<QpStats>>);

struct Recording {
    wbc: Wbc,
    stats: Arc<Mutex<QpStats>>,
}

impl ControllerKind for Measured {
    fn name(&self) -> &'static str {
        "wbc"
    }
    fn roles(&self) -> &'static [Role] {
        WbcKind.roles()
    }
    fn params(&self) -> &'static [ParamSpec] {
        WbcKind.params()
    }
    fn build(&self, values: &[f64], period: f64, body: &Body) -> Box<dyn Controller> {
        Box::new(Recording { wbc: Wbc::new(values, period, body), stats: self.0.clone() })
    }
    fn command(&self) -> Command {
        Command::Torques
    }
}

impl Controller for Recording {
    fn step(&mut self, observation: &Observation, dt: f64, out: &mut [f64]) {
        self.wbc.step(observation, dt, out);
    }
    fn uses_dynamics(&self) -> bool {
        true
    }
    fn step_dynamic(&mut self, o: &Observation, d: &Dynamics, dt: f64, out: &mut [f64]) {
        self.wbc.step_dynamic(o, d, dt, out);
        *self.stats.lock().unwrap() = self.wbc.stats();
    }
    fn intended_position(&self, time: f64) -> Option<[f64; 2]> {
        self.wbc.intended_position(time)
    }
}

fn params(kind: &dyn ControllerKind, text: &str) -> Vec<f64> {
    let (_, values) = control::parse_param_file(text).unwrap();
    control::resolve_params(kind.params(), &values).unwrap()
}

/// Best wall time of `repeats` runs, and the last outcome.
fn timed(repeats: usize, mut run: impl FnMut() -> TrialOutcome) -> (f64, TrialOutcome) {
    let mut best = f64::INFINITY;
    let mut outcome = None;
    for _ in 0..repeats {
        let start = Instant::now();
        outcome = Some(run());
        best = best.min(start.elapsed().as_secs_f64());
    }
    (best, outcome.unwrap())
}

fn main() {
    let robot = Robot::load("icub", None).expect("icub loads");
    let settings = TrialSettings::default();
    let flat = Context::new();
    let zmp = control::controller("zmp").unwrap();
    let zmp_params = params(zmp, include_str!("../../../params/zmp-icub-default.toml"));
    let stats = Arc::new(Mutex::new(QpStats::default()));
    let wbc = Measured(stats.clone());
    let wbc_params = params(&wbc, include_str!("../../../params/wbc-icub-default.toml"));

    let repeats = 3;
    let (zmp_time, zmp_outcome) =
        timed(repeats, || run_trial(&robot, zmp, &zmp_params, &flat, &settings));
    let (wbc_time, wbc_outcome) =
        timed(repeats, || run_trial(&robot, &wbc, &wbc_params, &flat, &settings));
    let qp = *stats.lock().unwrap();

    let steps = qp.solves - qp.relaxed;
    println!(
        "default walks on icub, {} s, control period {} s, best of {repeats}, one thread",
        settings.duration, settings.control_period
    );
    let walked = |o: &TrialOutcome| match o.fall_time {
        None => format!("walked, v_mean {:.3} m/s", o.features["v_mean"].unwrap_or(f64::NAN)),
        Some(t) => format!("fell at {t:.2} s"),
    };
    println!("{:<12} {:>10} {:>8}  outcome", "controller", "trial s", "× zmp");
    println!("{:<12} {:>10.3} {:>8.2}  {}", "zmp", zmp_time, 1.0, walked(&zmp_outcome));
    println!(
        "{:<12} {:>10.3} {:>8.2}  {}",
        "wbc",
        wbc_time,
        wbc_time / zmp_time,
        walked(&wbc_outcome)
    );
    println!(
        "wbc QP: {} variables, {} constraint rows (largest), {steps} control steps, \
         {:.1} interior-point iterations each, {} relaxed (joint limits dropped), {} failed",
        qp.variables,
        qp.constraints,
        qp.iterations as f64 / qp.solves as f64,
        qp.relaxed,
        qp.failures
    );
    println!(
        "wbc QP build + solve: {:.3} ms per control step, {:.0}% of the wbc trial",
        1e3 * qp.seconds / steps as f64,
        100.0 * qp.seconds / wbc_time
    );

    let again = run_trial(&robot, &wbc, &wbc_params, &flat, &settings);
    let same = again.features.iter().all(|(name, value)| {
        value.map(f64::to_bits) == wbc_outcome.features[name].map(f64::to_bits)
    }) && again.fall_time == wbc_outcome.fall_time;
    println!("the same trial twice: {}", if same { "identical features" } else { "DIFFERENT" });

    println!("\nfloor friction (configs/icub-friction.toml), default wbc parameters:");
    println!("{:>8}  outcome", "friction");
    for friction in [0.05, 0.10, 0.25, 0.50, 0.75, 1.00, 1.25, 1.50] {
        let context: Context = [("friction".to_string(), friction)].into_iter().collect();
        let outcome = run_trial(&robot, &wbc, &wbc_params, &context, &settings);
        println!("{friction:>8.2}  {}", walked(&outcome));
    }
}
