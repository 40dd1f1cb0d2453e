//! Commands that chain other commands (`demo`, `study`): each stage is the
//! very command a user would type, printed, then parsed as `gaitlab` would.

use anyhow::anyhow;
use clap::FromArgMatches;

use crate::CliError;

/// A subcommand's arguments from its command line, as `gaitlab` parses them.
fn parse<T: clap::Args + FromArgMatches>(argv: &[String]) -> Result<T, CliError> {
    let command = T::augment_args(clap::Command::new("gaitlab"));
    let matches =
        command.try_get_matches_from(argv).map_err(|e| CliError::Failed(anyhow!("{e}")))?;
    T::from_arg_matches(&matches).map_err(|e| CliError::Failed(anyhow!("{e}")))
}

/// Prints the command, then parses it.
pub fn command<T: clap::Args + FromArgMatches>(argv: Vec<String>) -> Result<T, CliError> {
    println!("$ gaitlab {}\n", argv.join(" "));
    parse(&argv)
}

/// A stage's heading.
pub fn stage(title: &str) {
    println!("\n== {title}\n");
}

/// `argv`, then `--workers N` if a number of workers was asked for.
pub fn with_workers(mut argv: Vec<String>, workers: Option<usize>) -> Vec<String> {
    if let Some(n) = workers {
        argv.extend(["--workers".to_owned(), n.to_string()]);
    }
    argv
}

pub fn strings(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}
