//! The `sphdem` command line.

use clap::{Parser, Subcommand};
use sphdem::case::{self, ConfigError, Override, TimeStep};
use sphdem::run::{self, RunError, RunOptions};
use sphdem::simulation::Simulation;
use sphdem::{bench, examples, render};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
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
    Run {
        case: PathBuf,
        /// Output folder (default runs/<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a key, e.g. simulation.end_time=0.2 or phase.0.viscosity=0.01.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar or summary.
        #[arg(long)]
        quiet: bool,
        /// Overwrite a non-empty output folder.
        #[arg(long)]
        force: bool,
        /// Do not draw OUT/preview.png (a cut through the vessel axis) of the
        /// last snapshot.
        #[arg(long)]
        no_preview: bool,
        /// Stop after N steps with a final snapshot, as if the end time were
        /// reached then.
        #[arg(long, value_name = "N")]
        max_steps: Option<u64>,
    },
    /// Draw the CSV snapshots of a run as PNG frames in RUN_DIR/render/.
    Render {
        run_dir: PathBuf,
        #[arg(long, value_enum, default_value = "cut")]
        view: render::View,
        #[arg(long = "color", value_enum, default_value = "phase")]
        colour: render::Colour,
        /// Only this step (default: every snapshot).
        #[arg(long)]
        step: Option<u64>,
        /// Also write RUN_DIR/render/movie.gif of every snapshot.
        #[arg(long)]
        movie: bool,
        /// Frame width in pixels.
        #[arg(long, default_value_t = 900)]
        width: u32,
    },
    /// Draw the diagnostics time series (particle counts, kinetic energy,
    /// cavity) of a run as PNGs in RUN_DIR.
    Plot { run_dir: PathBuf },
    /// Continue a run from its checkpoint.bin (after Ctrl-C, a crash or an
    /// instability); the outputs are those of an uninterrupted run.
    Resume {
        /// The run folder.
        dir: PathBuf,
        /// Change simulation.end_time, simulation.dt, simulation.cfl,
        /// simulation.max_speed or output.checkpoint_interval.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long)]
        threads: Option<usize>,
        #[arg(long)]
        quiet: bool,
    },
    /// Validate a case and print particle counts, neighbours and time-step limits.
    Check {
        case: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Write a built-in example case.
    Init {
        /// Example name (see --list).
        example: Option<String>,
        /// Folder to write it into (default: current folder).
        dir: Option<PathBuf>,
        #[arg(long)]
        list: bool,
    },
    /// Measure throughput on a named case (converter-steel, converter-1m,
    /// dam-break), any example or a case file.
    Bench {
        /// Bench case, example name or case file (default converter-steel).
        case: Option<String>,
        /// Override a key, as for `run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, default_value_t = 50)]
        steps: u64,
        #[arg(long)]
        threads: Option<usize>,
        /// Rescale the resolution to about this many fluid particles.
        #[arg(long)]
        particles: Option<usize>,
        /// Append the result row to this CSV file.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Run the reference cases and write DIR/report.md with a PNG per case.
    Validate {
        /// The reduced set meant for CI (a few minutes on 2 cores).
        #[arg(long)]
        quick: bool,
        /// Report folder (default runs/validate); report.md and the PNGs
        /// there are replaced.
        #[arg(long, default_value = "runs/validate")]
        out: PathBuf,
        /// Exit with code 4 when any check misses its tolerance.
        #[arg(long)]
        strict: bool,
        /// Run only this case (repeatable; see the list in README.md).
        #[arg(long = "case", value_name = "NAME")]
        cases: Vec<String>,
        #[arg(long)]
        threads: Option<usize>,
        /// Write the case files the set runs into DIR (TOML, and CSV for
        /// their initial particles) instead of running them.
        #[arg(long, value_name = "DIR")]
        export: Option<PathBuf>,
    },
}

enum Failure {
    BadInput(String),
    /// `validate --strict`: the report is written, a check failed (exit 4).
    ChecksFailed(String),
    Unstable(String),
    Other(String),
    /// Stopped by SIGINT or SIGTERM with a checkpoint (exit 130).
    Interrupted(String),
}

impl From<ConfigError> for Failure {
    fn from(e: ConfigError) -> Self {
        Failure::BadInput(e.to_string())
    }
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
    if let Some(missing) = missing_cpu_features() {
        eprintln!(
            "error: this sphdem was built for x86-64-v3 CPUs (.cargo/config.toml) and this CPU lacks {missing}; rebuild with RUSTFLAGS=\"-C target-cpu=x86-64\" cargo build --release"
        );
        return ExitCode::from(2);
    }
    let cli = Cli::parse();
    match dispatch(cli.command) {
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

/// A picture is a convenience: failing to draw one does not fail the run.
fn draw_preview(out: &Path) {
    if let Err(m) = preview(out) {
        eprintln!("warning: no preview: {m}");
    }
}

/// OUT/preview.png: the last snapshot, cut through the vessel axis, by phase.
fn preview(out: &std::path::Path) -> Result<(), String> {
    let files = render::scan(out)?;
    let last = files.snapshots.last().ok_or("no snapshots")?;
    render::render_png(
        &files,
        last,
        &render::Options::default(),
        &out.join("preview.png"),
    )
}

/// SIGINT and SIGTERM stop a run at the end of the current step with a
/// checkpoint; a second one exits at once (130).
fn catch_signals() -> Result<(), Failure> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    for sig in [SIGINT, SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(sig, 130, &run::STOP)
            .and_then(|_| signal_hook::flag::register(sig, &run::STOP))
            .map_err(|e| Failure::Other(format!("cannot handle signals: {e}")))?;
    }
    Ok(())
}

fn run_failure(e: RunError, out: &Path) -> Failure {
    match e {
        RunError::Output(m) => Failure::BadInput(m),
        RunError::Io(e) => Failure::Other(e.to_string()),
        RunError::Unstable(i, note) => Failure::Unstable(format!(
            "{i}\n{note}\n  diagnosis written to {}",
            out.join("diagnosis.txt").display()
        )),
        e @ RunError::Interrupted { .. } => Failure::Interrupted(format!(
            "{e}\n  continue with: sphdem resume {}",
            out.display()
        )),
    }
}

fn print_summary(summary: &run::Summary, out: &Path) {
    if let Some((step, time)) = summary.resumed_from {
        eprintln!("resumed at step {step} (t = {time:.6} s)");
    }
    eprintln!(
        "done: {} steps, {} snapshots in {} ({:.1} s, {:.3} M fluid-particle-steps/s)",
        summary.steps_taken,
        summary.snapshots,
        out.display(),
        summary.wall_seconds,
        summary.fluid_particle_steps / summary.wall_seconds.max(1e-9) * 1e-6
    );
}

fn set_threads(threads: Option<usize>) -> Result<(), Failure> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(Failure::BadInput("--threads must be at least 1".into()));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| Failure::Other(e.to_string()))?;
    }
    Ok(())
}

fn load(path: &Path, set: &[String]) -> Result<case::Case, Failure> {
    let overrides = set
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(case::load(path, &overrides)?)
}

fn dispatch(cmd: Command) -> Result<(), Failure> {
    match cmd {
        Command::Run {
            case,
            out,
            set,
            threads,
            quiet,
            force,
            no_preview,
            max_steps,
        } => {
            set_threads(threads)?;
            let c = load(&case, &set)?;
            let stem = case
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "case".into());
            let out = out.unwrap_or_else(|| PathBuf::from("runs").join(stem));
            let progress = !quiet && std::io::stderr().is_terminal();
            catch_signals()?;
            let summary = run::run(
                c,
                &RunOptions {
                    out: out.clone(),
                    force,
                    progress,
                    max_steps,
                },
            )
            .map_err(|e| run_failure(e, &out))?;
            if !quiet {
                print_summary(&summary, &out);
            }
            if !no_preview {
                draw_preview(&out);
            }
            Ok(())
        }
        Command::Resume {
            dir,
            set,
            threads,
            quiet,
        } => {
            set_threads(threads)?;
            let overrides = set
                .iter()
                .map(|s| Override::parse(s))
                .collect::<Result<Vec<_>, _>>()?;
            let progress = !quiet && std::io::stderr().is_terminal();
            catch_signals()?;
            let summary =
                run::resume(&dir, &overrides, progress).map_err(|e| run_failure(e, &dir))?;
            if !quiet {
                print_summary(&summary, &dir);
            }
            draw_preview(&dir);
            Ok(())
        }
        Command::Check { case, set } => check(&case, &set),
        Command::Render {
            run_dir,
            view,
            colour,
            step,
            movie,
            width,
        } => {
            let files = render::scan(&run_dir).map_err(Failure::BadInput)?;
            let opts = render::Options {
                view,
                colour,
                width,
            };
            let dir = run_dir.join("render");
            std::fs::create_dir_all(&dir)
                .map_err(|e| Failure::Other(format!("{}: {e}", dir.display())))?;
            let chosen: Vec<&render::Snapshot> = files
                .snapshots
                .iter()
                .filter(|s| step.is_none_or(|n| n == s.step))
                .collect();
            if chosen.is_empty() {
                return Err(Failure::BadInput(format!(
                    "{}: no snapshot at step {}",
                    run_dir.display(),
                    step.unwrap_or_default()
                )));
            }
            for snap in &chosen {
                let path = dir.join(format!("frame_{:06}.png", snap.step));
                render::render_png(&files, snap, &opts, &path).map_err(Failure::Other)?;
                println!("{}", path.display());
            }
            if movie {
                let path = dir.join("movie.gif");
                render::render_gif(&files, &opts, 150, &path).map_err(Failure::Other)?;
                println!("{}", path.display());
            }
            Ok(())
        }
        Command::Plot { run_dir } => {
            for path in render::plot_diagnostics(&run_dir).map_err(Failure::BadInput)? {
                println!("{}", path.display());
            }
            Ok(())
        }
        Command::Validate {
            quick,
            out,
            strict,
            cases,
            threads,
            export,
        } => {
            set_threads(threads)?;
            validate(quick, &out, strict, &cases, export.as_deref())
        }
        Command::Init { example, dir, list } => {
            if list || example.is_none() {
                for (name, about, _) in examples::EXAMPLES {
                    println!("{name:16} {about}");
                }
                return Ok(());
            }
            let name = example.expect("checked above");
            let text = examples::find(&name).ok_or_else(|| {
                let names: Vec<_> = examples::EXAMPLES.iter().map(|e| e.0).collect();
                Failure::BadInput(format!(
                    "unknown example `{name}` (examples: {})",
                    names.join(", ")
                ))
            })?;
            let dir = dir.unwrap_or_else(|| PathBuf::from("."));
            std::fs::create_dir_all(&dir)
                .map_err(|e| Failure::Other(format!("{}: {e}", dir.display())))?;
            let path = dir.join(format!("{name}.toml"));
            sphdem::io::write_atomic(&path, |w| std::io::Write::write_all(w, text.as_bytes()))
                .map_err(|e| Failure::Other(e.to_string()))?;
            println!("{}", path.display());
            Ok(())
        }
        Command::Bench {
            case,
            set,
            steps,
            threads,
            particles,
            csv,
        } => {
            set_threads(threads)?;
            let name = case.unwrap_or_else(|| "converter-steel".into());
            let named = bench::CASES.iter().find(|c| c.0 == name);
            let (example, scale, mut overrides) = match named {
                Some(&(_, example, scale, sets)) => (
                    Some(example),
                    scale,
                    sets.iter().map(|s| s.to_string()).collect(),
                ),
                None => (
                    examples::find(&name).map(|_| name.as_str()),
                    None,
                    Vec::new(),
                ),
            };
            overrides.extend(set);
            let mut c = match example {
                Some(e) => {
                    let text = examples::find(e).expect("bench cases name examples");
                    let parsed = overrides
                        .iter()
                        .map(|s| Override::parse(s))
                        .collect::<Result<Vec<_>, _>>()?;
                    case::parse(e, text, &parsed)?
                }
                None if !Path::new(&name).exists() => {
                    let cases: Vec<_> = bench::CASES.iter().map(|c| c.0).collect();
                    let names: Vec<_> = examples::EXAMPLES.iter().map(|e| e.0).collect();
                    return Err(Failure::BadInput(format!(
                        "`{name}` is no bench case ({}), example ({}) or case file",
                        cases.join(", "),
                        names.join(", ")
                    )));
                }
                None => load(Path::new(&name), &overrides)?,
            };
            if let Some(n) = particles.or(scale) {
                bench::scale_to(&mut c, n).map_err(Failure::BadInput)?;
            }
            let scratch = std::env::temp_dir().join(format!("sphdem-bench-{}", std::process::id()));
            let r = bench::run(&name, c, steps, &scratch).map_err(Failure::BadInput)?;
            println!(
                "case {}  threads {}  build {}  fluid particles {} ({})  boundary particles {}  neighbours/particle {:.1}",
                r.case,
                r.threads,
                if cfg!(target_feature = "avx2") {
                    "avx2"
                } else {
                    "baseline"
                },
                r.particles,
                r.phase_list(),
                r.boundary,
                r.neighbours
            );
            println!(
                "{} steps in {:.2} s: {:.2} steps/s, {:.3} M fluid-particle-steps/s, {:.1} M pair interactions/s",
                r.steps,
                r.seconds,
                r.steps_per_s,
                r.fluid_particle_steps_per_s * 1e-6,
                r.pair_interactions_per_s * 1e-6
            );
            let s = r.stage_seconds;
            println!(
                "stages (s): neighbours {:.3}  density {:.3}  forces {:.3}  DEM {:.3}  integration {:.3}",
                s[0], s[1], s[2], s[3], s[4]
            );
            let formats: Vec<String> = r
                .output_by_format
                .iter()
                .map(|(f, s)| format!("{} {s:.3} s", f.name()))
                .collect();
            println!(
                "one snapshot written in {:.3} s: {} (not in the step rate)",
                r.output_seconds,
                formats.join(", ")
            );
            match (r.peak_bytes, r.bytes_per_particle()) {
                (Some(b), Some(per)) => println!(
                    "peak memory {:.1} MiB, {:.0} bytes per particle (fluid and boundary)",
                    b as f64 / (1024.0 * 1024.0),
                    per
                ),
                _ => println!("peak memory: not measured on this system"),
            }
            if let Some(path) = csv {
                let exists = path.exists();
                let mut text = if exists {
                    std::fs::read_to_string(&path).map_err(|e| Failure::Other(e.to_string()))?
                } else {
                    format!("{}\n", bench::CSV_HEADER)
                };
                text.push_str(&r.csv_row());
                text.push('\n');
                sphdem::io::write_atomic(&path, |w| std::io::Write::write_all(w, text.as_bytes()))
                    .map_err(|e| Failure::Other(e.to_string()))?;
            }
            Ok(())
        }
    }
}

fn validate(
    quick: bool,
    out: &Path,
    strict: bool,
    only: &[String],
    export: Option<&Path>,
) -> Result<(), Failure> {
    use sphdem::validate::{self, Set, Status};
    let names = validate::case_names();
    if let Some(bad) = only.iter().find(|c| !names.contains(&c.as_str())) {
        return Err(Failure::BadInput(format!(
            "unknown validation case `{bad}` (cases: {})",
            names.join(", ")
        )));
    }
    let set = if quick { Set::Quick } else { Set::Full };
    if let Some(dir) = export {
        for path in validate::export(set, only, dir).map_err(Failure::Other)? {
            println!("{}", path.display());
        }
        return Ok(());
    }
    let start = std::time::Instant::now();
    let reports = validate::run_cases(set, only, |name| eprintln!("validate: {name} ..."));
    let seconds = start.elapsed().as_secs_f64();
    let path = validate::write_report(&reports, set, seconds, out).map_err(Failure::Other)?;
    let checks = || reports.iter().flat_map(|r| &r.checks);
    let failed = checks().filter(|c| c.status == Status::Fail).count();
    let passed = checks().filter(|c| c.status == Status::Pass).count();
    for r in &reports {
        for c in &r.checks {
            if c.status == Status::Fail {
                eprintln!(
                    "FAIL {}: {}: {} (tolerance {})",
                    r.name, c.metric, c.result, c.tolerance
                );
            }
        }
    }
    eprintln!(
        "validate: {passed} checks passed, {failed} failed in {seconds:.0} s; report {}",
        path.display()
    );
    if strict && failed > 0 {
        return Err(Failure::ChecksFailed(format!(
            "{failed} validation checks missed their tolerance (see {})",
            path.display()
        )));
    }
    Ok(())
}

fn check(path: &Path, set: &[String]) -> Result<(), Failure> {
    let c = load(path, set)?;
    let fixed = match c.simulation.dt {
        TimeStep::Fixed(dt) => Some(dt),
        TimeStep::Auto(_) => None,
    };
    let gmag = c.simulation.gravity_norm();
    let sim = Simulation::try_new(c).map_err(Failure::BadInput)?;
    println!(
        "{}: valid ({:?} scheme)",
        path.display(),
        sim.case.simulation.scheme
    );
    for (p, f) in sim.setup.props.iter().zip(&sim.state.fluid) {
        println!(
            "  phase {:12} {:>9} particles  mass {:.4e} kg",
            p.name,
            f.len(),
            p.mass
        );
    }
    println!(
        "  boundary           {:>9} particles",
        sim.state.boundary.len()
    );
    let n = sim.setup.props.len();
    for a in 0..n {
        for b in a + 1..n {
            println!(
                "  {} - {}: {:?}",
                sim.setup.props[a].name,
                sim.setup.props[b].name,
                sim.setup.interactions.table[a][b]
            );
        }
    }
    for line in run::source_report(&sim) {
        println!("  {line}");
    }
    println!(
        "  neighbours per fluid particle: {:.1}",
        sim.mean_neighbours()
    );
    let l = sim.limits();
    let (stable, binding) = l.stable_dt();
    println!("  time-step limits at t = 0 (s):");
    println!(
        "    CFL      {:.3e}  (cfl {} x h_s / (c + |v|max), h_s = {:.4e} m, c = {:.4} m/s, |v|max = {:.4} m/s with the jets)",
        l.cfl_factor * l.cfl,
        l.cfl_factor,
        l.hs,
        l.sound_speed,
        l.flow_speed
    );
    let part = |v: f64| {
        if v > 0.0 {
            format!("{:.3e}", l.cfl_factor * l.hs / v)
        } else {
            "none".to_string()
        }
    };
    println!(
        "      of which sound speed {}  (cfl x h_s / c), jet and flow speed {}  (cfl x h_s / |v|max)",
        part(l.sound_speed),
        part(l.flow_speed)
    );
    println!("    force    {:.3e}", l.cfl_factor * l.force);
    println!("    viscous  {:.3e}", l.viscous);
    println!("    surface  {:.3e}", l.surface_tension);
    if let Some(c) = &sim.setup.contact {
        println!(
            "    DEM reach {:.3e}  ((h - 2 r) / (2 |v|max): the contact list covers the step)",
            l.dem_reach
        );
        let step = fixed.unwrap_or(stable);
        let sub = l.dem_contact / sim.case.dem.steps_per_contact;
        println!(
            "    DEM contact {:.3e}  (Hertz duration at twice the top speed, K = {:.3e}, contact distance {:.4} m; sub-stepped, it does not limit dt): {} sub-steps of {:.3e} s per step",
            l.dem_contact,
            c.stiffness,
            c.reach,
            (step / sub).ceil().max(1.0),
            sub
        );
    }
    println!("    binding: {binding}, {stable:.3e}");
    // Flow speeds the weakly compressible model must stay well below.
    let height: f64 = sim
        .case
        .blocks
        .iter()
        .map(|b| b.max[2] - sim.case.domain.min[2])
        .fold(0.0, f64::max);
    let u_est = (2.0 * gmag * height).sqrt();
    for p in &sim.setup.props {
        let c0 = p.eos.sound_speed();
        if u_est > 0.0 && c0 < 10.0 * u_est {
            println!(
                "  warning: phase {} sound speed {c0:.3} m/s is below 10 x the free-fall speed {u_est:.3} m/s: density errors above 1 %",
                p.name
            );
        }
    }
    let warnings = run::dt_warnings(&sim);
    for w in &warnings {
        println!("  warning: {w}");
    }
    match fixed {
        Some(dt) if warnings.is_empty() => {
            println!(
                "  fixed dt = {dt:.3e} s respects every limit ({:.2}x the binding one)",
                dt / stable
            )
        }
        Some(_) => {}
        None => println!("  dt = \"auto\": each step takes the binding limit"),
    }
    Ok(())
}
