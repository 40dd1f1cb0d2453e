//! The `gaitlab` command line: thin clap commands over the `lab` and `sim` crates.

mod adapt;
mod adapt_eval;
mod chain;
mod common;
mod correlate;
mod demo;
mod error;
mod explore;
mod export;
mod params;
mod report;
mod robot;
mod sensitivity;
mod study;
mod trial;

use clap::{Parser, Subcommand};

pub use error::CliError;

#[derive(Parser)]
#[command(
    name = "gaitlab",
    version,
    about = "Tune humanoid walking controllers in simulation and adapt them to unseen terrain"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one walking trial and print its features.
    Trial(trial::Args),
    /// Check a robot before exploring it: body, joint map, actuators, directions, standing.
    Robot(robot::Args),
    /// Tune the controller's parameters with NSGA-II in each context of a config; store every trial.
    Explore(explore::Args),
    /// Write a run store's table as CSV.
    Export(export::Args),
    /// Write figures and an offline index.html (with walk replays) of a run store.
    Report(report::Args),
    /// Test every front solution in every context of Θ_s (D_s) and print the sensitivity tables.
    Sensitivity(sensitivity::Args),
    /// Correlate the tuned parameters with each other, the objectives and success; choose and prune them.
    Correlate(correlate::Args),
    /// Adapt to one unknown context: identify it with one trial, choose the solution that meets the requirements, walk it.
    Adapt(adapt::Args),
    /// Evaluate the adaptation like the thesis: ID vs random vs naive (and the oracle) at many unknown contexts.
    AdaptEval(adapt_eval::Args),
    /// The whole pipeline on the built-in robot in a few minutes: explore, sensitivity, adapt to an unseen slope.
    Demo(demo::Args),
    /// A thesis study at a chosen scale: its stages on one store, then our tables beside the thesis's.
    Study(study::Args),
}

fn main() {
    quiet_panic_for_closed_stdout();
    let cli = Cli::parse();
    if let Err(error) = run(cli.command) {
        eprintln!("gaitlab: {error}");
        std::process::exit(error.exit_code());
    }
}

fn run(command: Command) -> Result<(), CliError> {
    match command {
        Command::Trial(args) => trial::run(args),
        Command::Robot(args) => robot::run(args),
        Command::Explore(args) => explore::run(args),
        Command::Export(args) => export::run(args),
        Command::Report(args) => report::run(args),
        Command::Sensitivity(args) => sensitivity::run(args),
        Command::Correlate(args) => correlate::run(args),
        Command::Adapt(args) => adapt::run(args),
        Command::AdaptEval(args) => adapt_eval::run(args),
        Command::Demo(args) => demo::run(args),
        Command::Study(args) => study::run(args),
    }
}

/// `gaitlab … | head`: when the reader closes stdout, print nothing more and
/// exit with 141 (a process ended by SIGPIPE), as Unix tools do, instead of
/// panicking. (SIGPIPE itself stays ignored: external workers that die must
/// not take gaitlab with them.)
fn quiet_panic_for_closed_stdout() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info.payload().downcast_ref::<String>().map_or("", String::as_str);
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info)
    }));
}
