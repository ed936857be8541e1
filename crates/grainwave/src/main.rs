//! The `grainwave` command line: a thin layer over the library crates.
//!
//! Each subcommand lives in its own file under `cmd/` and exposes `Args` (clap) and
//! `run(args) -> miette::Result<()>`. Register a new one in [`Command`] and [`main`].

#![allow(clippy::result_large_err)]

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

mod cmd;

#[derive(Parser, Debug)]
#[command(
    name = "grainwave",
    version,
    about = "Simulate and analyse pressure waves in granular media"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate a scenario and write its run folder.
    Run(cmd::run::Args),
    /// Prepare a packing (lattice, mixture, deposition, jamming, tapping, cycles) and write its state.
    Prepare(cmd::prepare::Args),
    /// Run a grid of scenario variants in parallel.
    Sweep(cmd::sweep::Args),
    /// Time of flight, speed and amplitude of sensor records; fits; live --watch.
    Tof(cmd::tof::Args),
    /// Cut a continuous recording into triggered records.
    Segment(cmd::segment::Args),
    /// Calibrate a pressure log, find flight phases, attach them to results.
    Pressure(cmd::pressure::Args),
    /// Throughput benchmarks.
    Bench(cmd::bench::Args),
    /// Print version and build information.
    Version(cmd::version::Args),
    /// High-speed video: CINE files and image sequences, wave fronts, difference frames, drop batches.
    Video(cmd::video::Args),
    /// Photoelasticity: disk stresses, polariscope images and movies, G², force inversion.
    Photoelastic(cmd::photoelastic::Args),
}

/// The command line, with negative values accepted by every numeric flag (the flags'
/// value parsers then refuse out-of-range values with the valid range).
fn command() -> clap::Command {
    cmd::flags::accept_negative_numbers(Cli::command())
}

/// Ctrl-C (and SIGTERM): remove the unfinished outputs (staging folders, temporary files)
/// and exit with status 130, so that an interrupted command leaves nothing behind.
fn on_interrupt() {
    let removed = grainwave_io::cleanup::remove_all();
    match removed.first() {
        Some(first) if removed.len() == 1 => {
            eprintln!(
                "\ninterrupted: nothing written (removed the unfinished {})",
                first.display()
            )
        }
        Some(_) => eprintln!(
            "\ninterrupted: nothing written (removed {} unfinished outputs)",
            removed.len()
        ),
        None => eprintln!("\ninterrupted"),
    }
    std::process::exit(130);
}

fn main() -> miette::Result<()> {
    if let Err(e) = ctrlc::set_handler(on_interrupt) {
        eprintln!("warning: no Ctrl-C handler ({e}): an interrupted command may leave a .partial folder");
    }
    let matches = command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    // an `mpi` build runs the packing benchmark decomposed over the ranks; the other
    // commands are one process each
    let on_ranks =
        matches!(&cli.command, Command::Bench(a) if cfg!(feature = "mpi") && cmd::bench::on_ranks(a));
    if !matches!(cli.command, Command::Version(_)) && !on_ranks {
        cmd::ranks::refuse_several_ranks()?;
    }
    match cli.command {
        Command::Run(a) => cmd::run::run(a),
        Command::Prepare(a) => cmd::prepare::run(a),
        Command::Sweep(a) => cmd::sweep::run(a),
        Command::Tof(a) => cmd::tof::run(a),
        Command::Segment(a) => cmd::segment::run(a),
        Command::Pressure(a) => cmd::pressure::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        Command::Version(a) => cmd::version::run(a),
        Command::Video(a) => cmd::video::run(a),
        Command::Photoelastic(a) => cmd::photoelastic::run(a),
    }
}

#[cfg(test)]
mod tests {
    /// Every numeric flag of every subcommand takes a negative value (no "use `-- -1`") and
    /// refuses NaN, infinity and out-of-range values with a message naming the flag and the
    /// valid range.
    #[test]
    fn every_numeric_flag_accepts_negatives_and_names_its_range() {
        let problems = crate::cmd::flags::check_all(&super::command());
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }
}
