//! The `sphdem` command line: the subcommands (`cli`) and their exit codes.

mod cli;

use clap::{Parser, Subcommand};
use cli::Failure;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "sphdem",
    version,
    about = "SPH-DEM simulator for multiphase flows with extreme density ratios"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case.
    Run(cli::run::RunArgs),
    /// Draw the CSV snapshots of a run as PNG frames in RUN_DIR/render/.
    Render(cli::render::RenderArgs),
    /// Draw the diagnostics time series (particle counts, kinetic energy,
    /// cavity) of a run as PNGs in RUN_DIR.
    Plot(cli::render::PlotArgs),
    /// Continue a run from its checkpoint.bin (after Ctrl-C, a crash or an
    /// instability); the outputs are those of an uninterrupted run.
    Resume(cli::run::ResumeArgs),
    /// Validate a case and print particle counts, neighbours and time-step limits.
    Check(cli::check::CheckArgs),
    /// Write a built-in example case.
    Init(cli::init::InitArgs),
    /// Measure throughput on a named case (converter-thesis, converter-1m,
    /// dam-break), any example or a case file.
    Bench(cli::bench::BenchArgs),
    /// Run the reference cases and write DIR/report.md with a PNG per case.
    Validate(cli::validate::ValidateArgs),
}

/// The instruction-set extensions this build was compiled for that the CPU
/// lacks (checked before anything else runs, so an old CPU gets a message,
/// not an illegal instruction).
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
fn missing_cpu_features() -> Option<String> {
    let missing: Vec<&str> = [
        ("avx2", is_x86_feature_detected!("avx2")),
        ("fma", is_x86_feature_detected!("fma")),
        ("bmi1", is_x86_feature_detected!("bmi1")),
        ("bmi2", is_x86_feature_detected!("bmi2")),
        ("lzcnt", is_x86_feature_detected!("lzcnt")),
        ("movbe", is_x86_feature_detected!("movbe")),
    ]
    .into_iter()
    .filter(|&(_, present)| !present)
    .map(|(name, _)| name)
    .collect();
    (!missing.is_empty()).then(|| missing.join(", "))
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
fn missing_cpu_features() -> Option<String> {
    None
}

fn main() -> ExitCode {
    // A reader that stops early (`sphdem check case.toml | head`) ends the
    // process quietly, as it does any Unix tool: Rust ignores SIGPIPE, and
    // the next print would panic on the broken pipe.
    // SAFETY: restoring a signal's default disposition at start-up, before
    // any thread exists, has no memory effects.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    if let Some(missing) = missing_cpu_features() {
        eprintln!(
            "error: this sphdem was built for x86-64-v3 CPUs (.cargo/config.toml) and this CPU lacks {missing}; rebuild with RUSTFLAGS=\"-C target-cpu=x86-64\" cargo build --release"
        );
        return ExitCode::from(2);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cli::run::run(a),
        Command::Resume(a) => cli::run::resume(a),
        Command::Render(a) => cli::render::render(a),
        Command::Plot(a) => cli::render::plot(a),
        Command::Check(a) => cli::check::check(a),
        Command::Init(a) => cli::init::init(a),
        Command::Bench(a) => cli::bench::bench(a),
        Command::Validate(a) => cli::validate::validate(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::BadInput(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Err(Failure::Unstable(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(3)
        }
        Err(Failure::ChecksFailed(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(4)
        }
        Err(Failure::Other(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
        Err(Failure::Interrupted(m)) => {
            eprintln!("{m}");
            ExitCode::from(130)
        }
    }
}
