//! The `humdyn` command: inspect, export, evaluate, simulate and benchmark
//! models; run scenarios; inverse dynamics of recorded trials; reports.

mod commands;
mod figures;
mod normative;
mod output;
mod plot;
mod report;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// humdyn — dynamics of human bodies and humanoid robots.
#[derive(Parser)]
#[command(name = "humdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Inspect, build and convert models.
    Model {
        #[command(subcommand)]
        command: ModelCommand,
    },
    /// Evaluate the algorithms on states read from a JSON file.
    Eval(commands::eval::Args),
    /// Time every algorithm on seeded random states.
    Bench(commands::bench::Args),
    /// Run the BDF integrator on a standard stiff test problem, with its statistics and timing.
    BenchOde(commands::bench_ode::Args),
    /// Simulate a model from an initial state under its joint forces; write the samples as CSV.
    Simulate(commands::simulate::SimulateArgs),
    /// Run a scenario file; write its results into a folder.
    Run(commands::simulate::RunArgs),
    /// Inverse dynamics of a recorded motion (OpenSim coordinates, force plates): joint torques, reactions, residuals.
    Inverse(commands::inverse::Args),
    /// Write or refresh a run's report (OUTDIR/report.html, animation.gltf) and print its path.
    View(commands::view::Args),
}

#[derive(Subcommand)]
enum ModelCommand {
    /// Bodies, joints, sizes, mass and tree of a model.
    Info(commands::info::Args),
    /// Build the 17-segment human body from a height and mass; write it as a model file.
    Human(commands::human::Args),
    /// Draw a model's shapes, joints, sites and centre of mass from the front and the side (SVG).
    Picture(commands::picture::Args),
    /// Write a model as URDF.
    Export {
        /// The model file (.urdf).
        file: PathBuf,
        /// Add a free root joint (URDF input).
        #[arg(long)]
        floating: bool,
        /// Where to write the URDF.
        #[arg(short, long)]
        output: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Model { command: ModelCommand::Info(a) } => commands::info::run(&a),
        Command::Model { command: ModelCommand::Human(a) } => commands::human::run(&a),
        Command::Model { command: ModelCommand::Picture(a) } => commands::picture::run(&a),
        Command::Model { command: ModelCommand::Export { file, floating, output } } => {
            commands::export::run(&file, floating, &output)
        }
        Command::Eval(a) => commands::eval::run(&a),
        Command::Bench(a) => commands::bench::run(&a),
        Command::BenchOde(a) => commands::bench_ode::run(&a),
        Command::Simulate(a) => commands::simulate::run_simulate(&a),
        Command::Run(a) => commands::simulate::run_scenario(&a),
        Command::Inverse(a) => commands::inverse::run(&a),
        Command::View(a) => commands::view::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
