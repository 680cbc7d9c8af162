//! A whole run: the output folder, snapshots at the output interval,
//! diagnostics, progress, checkpoints and resume, and the stop on
//! instability or on a signal.

pub mod checkpoint;
mod folder;
mod nozzles;
mod progress;
mod report;

pub use folder::{check_writable, prepare_output};
pub use nozzles::{
    NOZZLES_CSV_HEADER, NOZZLES_FILE, NozzleJet, PROFILE_DIR, cavity_profile_csv, nozzle_jets,
    nozzle_table, nozzle_warnings, nozzles_csv,
};
pub use progress::{DiagnosticsCsv, MixingReport, RunProgress};
pub use report::{
    Length, MAX_STEPS, RATE_PER_THREAD, dt_warnings, resolved_settings, run_length, source_report,
    surface_tension_warnings,
};

use crate::case::{Case, Override};
use crate::io;
use crate::io::Format;
use crate::output::{
    write_boundary, write_particles, write_particles_as, write_series, write_vtu_piece,
};
use crate::ranks::{Ranks, Solo};
use crate::simulation::Simulation;
use crate::world::{Instability, TrafficReport};
use checkpoint::Checkpoint;
use folder::remove_snapshots_after;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Set (by the binary's SIGINT/SIGTERM handler) to stop a run at the end of
/// the current step with a checkpoint.
pub static STOP: AtomicBool = AtomicBool::new(false);

#[derive(Debug)]
pub enum RunError {
    /// The output folder cannot be used, the case cannot be set up, or
    /// there is no usable checkpoint to resume (exit 2).
    Output(String),
    /// The case sets up but cannot be run as set (a run that would never
    /// end), found before anything is written (exit 2): the message names
    /// the key.
    Case(String),
    Io(std::io::Error),
    /// The instability, and where the last good state was kept.
    Unstable(Box<Instability>, String),
    /// Stopped by a signal after writing a checkpoint (exit 130).
    Interrupted {
        step: u64,
        time: f64,
        checkpoint: PathBuf,
    },
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Output(m) | RunError::Case(m) => write!(f, "{m}"),
            RunError::Io(e) => write!(f, "{e}"),
            RunError::Unstable(i, note) => write!(f, "{i}\n{note}"),
            RunError::Interrupted {
                step,
                time,
                checkpoint,
            } => write!(
                f,
                "interrupted at step {step} (t = {time:.6} s): checkpoint written to {}",
                checkpoint.display()
            ),
        }
    }
}

impl From<std::io::Error> for RunError {
    fn from(e: std::io::Error) -> Self {
        RunError::Io(e)
    }
}

/// How a run shows its progress on stderr.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    Quiet,
    /// A bar redrawn in place: a terminal.
    Bar,
    /// A line every [`PROGRESS_LINE_SECONDS`]: a log file or a pipe, where
    /// a bar would be lost.
    Lines,
}

/// Wall seconds between two progress lines.
pub const PROGRESS_LINE_SECONDS: f64 = 60.0;

pub struct RunOptions {
    pub out: PathBuf,
    pub force: bool,
    pub progress: Progress,
    /// Stop after this many steps, as if `simulation.end_time` were
    /// reached then (a final snapshot): for trials and scripts.
    pub max_steps: Option<u64>,
}

pub struct Summary {
    /// The step reached (counted from t = 0, across resumes).
    pub steps: u64,
    /// Steps and snapshots of this invocation.
    pub steps_taken: u64,
    pub snapshots: usize,
    pub wall_seconds: f64,
    pub fluid_particle_steps: f64,
    /// The step and time a resumed run started from.
    pub resumed_from: Option<(u64, f64)>,
    /// The probes' mixing time, where the case has `[mixing]`.
    pub mixing: Option<MixingReport>,
    /// Over several ranks: what each rank's exchanges carried, in rank
    /// order.
    pub traffic: Option<Vec<TrafficReport>>,
}

/// One snapshot of `sim`'s particles, all of them; over several ranks
/// (`pieces`) the VTU files are the ranks' pieces, already written.
fn snapshot(
    sim: &Simulation,
    out: &Path,
    p: &mut RunProgress,
    pieces: bool,
) -> std::io::Result<()> {
    match pieces {
        false => write_particles(sim, out)?,
        true => {
            let formats: Vec<Format> = (sim.case.output.format.iter().copied())
                .filter(|&f| f != Format::Vtu)
                .collect();
            write_particles_as(sim, out, &formats)?
        }
    }
    write_series(sim, out, &mut p.series, if pieces { "pvtu" } else { "vtu" })?;
    if let Some(text) = cavity_profile_csv(sim) {
        let dir = out.join(PROFILE_DIR);
        std::fs::create_dir_all(&dir)?;
        let file = dir.join(format!("profile_{:06}.csv", sim.state.step));
        io::write_atomic(&file, |w| w.write_all(text.as_bytes()))?;
    }
    let diag = &mut p.diagnostics;
    diag.record(sim);
    io::write_atomic(&out.join("diagnostics.csv"), |w| {
        w.write_all(diag.text.as_bytes())
    })?;
    p.snapshots += 1;
    p.last_written = Some(sim.state.step);
    Ok(())
}

pub fn run(case: Case, opts: &RunOptions) -> Result<Summary, RunError> {
    run_over(case, opts, Box::new(Solo))
}

/// A run over `ranks` (one process: [`run`]): every rank builds the case
/// and takes part in every step; rank 0 alone writes the folder, the
/// snapshots gathered to it in one process's order.
pub fn run_over(case: Case, opts: &RunOptions, ranks: Box<dyn Ranks>) -> Result<Summary, RunError> {
    let mut sim = Simulation::try_new(case).map_err(RunError::Case)?;
    run_length(&sim, rayon::current_num_threads()).map_err(RunError::Case)?;
    let root = ranks.rank() == 0;
    let out = &opts.out;
    let settings = resolved_settings(&sim);
    let prepared = if root {
        prepare_folder(&sim, out, &settings, opts.force)
    } else {
        Ok(())
    };
    // Every rank stops with the root if it could not write its folder.
    let ready = ranks.all_gather(vec![prepared.is_ok() as u8])[0] == [1];
    prepared?;
    if !ready {
        return Err(RunError::Output(
            "rank 0 could not prepare the output folder".into(),
        ));
    }
    sim.distribute(ranks);
    let progress = RunProgress {
        diagnostics: DiagnosticsCsv::new(&sim),
        series: Vec::new(),
        next_output: 0.0,
        next_checkpoint: sim.case.checkpoint_interval().map(|_| 0.0),
        last_written: None,
        snapshots: 0,
    };
    let show = if root { opts.progress } else { Progress::Quiet };
    drive(sim, settings, progress, out, show, None, opts.max_steps)
}

/// The run folder before the first step: `settings.toml`, the walls, the
/// nozzles' table, and the warnings.
fn prepare_folder(
    sim: &Simulation,
    out: &Path,
    settings: &str,
    force: bool,
) -> Result<(), RunError> {
    prepare_output(out, force)?;
    io::write_atomic(&out.join("settings.toml"), |w| {
        w.write_all(settings.as_bytes())
    })?;
    write_boundary(sim, out)?;
    let jets = nozzle_jets(sim);
    if !jets.is_empty() {
        let text = nozzles_csv(&jets);
        io::write_atomic(&out.join(NOZZLES_FILE), |w| w.write_all(text.as_bytes()))?;
    }
    for w in nozzle_warnings(sim, &jets)
        .into_iter()
        .chain(dt_warnings(sim))
        .chain(surface_tension_warnings(sim))
    {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// A snapshot of the whole run: over several ranks, each rank writes its
/// piece of the VTU files, and the particles gathered to rank 0 the rest;
/// the others only count it.
fn snapshot_whole(sim: &mut Simulation, out: &Path, p: &mut RunProgress) -> std::io::Result<()> {
    let Some(part) = &sim.partition else {
        return snapshot(sim, out, p, false);
    };
    let (rank, ranks) = (part.rank(), part.size());
    let piece = write_vtu_piece(sim, out, (rank, ranks));
    // Every rank learns whether any failed, so none waits alone.
    if sim.any_over_ranks(piece.is_err()) {
        return Err(piece.err().unwrap_or_else(|| {
            std::io::Error::other("another rank could not write its VTU piece")
        }));
    }
    match sim.gather_fluid() {
        Some(whole) => {
            let local = sim.hold_whole(whole);
            let written = snapshot(sim, out, p, true);
            sim.release_whole(local);
            written
        }
        None => {
            p.snapshots += 1;
            p.last_written = Some(sim.state.step);
            Ok(())
        }
    }
}

/// The keys `resume --set` may change: none of them changes what the state
/// holds or what has been written.
pub const RESUME_KEYS: [&str; 5] = [
    "simulation.end_time",
    "simulation.dt",
    "simulation.cfl",
    "simulation.max_speed",
    "output.checkpoint_interval",
];

/// Continues the run in `dir` from its `checkpoint.bin`; the outputs are
/// those of an uninterrupted run. `overrides` may change the keys of
/// [`RESUME_KEYS`] (a smaller dt after an instability, a later end).
pub fn resume(dir: &Path, overrides: &[Override], show: Progress) -> Result<Summary, RunError> {
    resume_over(dir, overrides, show, Box::new(Solo))
}

/// A checkpoint read and checked against its folder, before a world is
/// built from it.
struct Loaded {
    case: Case,
    checkpoint: Checkpoint,
    old_interval: Option<f64>,
    path: PathBuf,
}

/// Reads rank `rank`'s checkpoint in `dir` (of a run over `ranks`) and
/// checks it against the folder's settings and the rank count.
fn load_checkpoint(
    dir: &Path,
    overrides: &[Override],
    rank: usize,
    ranks: usize,
) -> Result<Loaded, RunError> {
    if let Some(o) = overrides
        .iter()
        .find(|o| !RESUME_KEYS.contains(&o.key.as_str()))
    {
        return Err(RunError::Output(format!(
            "--set {}: resume can only change {}; start a new run for other changes",
            o.key,
            RESUME_KEYS.join(", ")
        )));
    }
    let path = dir.join(checkpoint::file(rank));
    if !path.exists() {
        return Err(RunError::Output(format!(
            "{}: no checkpoint to resume from (is {} a run folder? checkpoints follow output.checkpoint_interval, Ctrl-C and an instability)",
            path.display(),
            dir.display()
        )));
    }
    let c = checkpoint::read(&path).map_err(RunError::Output)?;
    let part = c.part.as_ref().map(|p| (p.rank as usize, p.ranks as usize));
    match part {
        None if ranks == 1 => {}
        Some((r, n)) if (r, n) == (rank, ranks) => {}
        Some((_, n)) => {
            return Err(RunError::Output(format!(
                "{}: taken over {n} ranks; resume it over as many: mpirun -np {n} sphdem resume {}",
                path.display(),
                dir.display()
            )));
        }
        None => {
            return Err(RunError::Output(format!(
                "{}: taken by one process; resume it without mpirun",
                path.display()
            )));
        }
    }
    let settings_path = dir.join("settings.toml");
    match std::fs::read_to_string(&settings_path) {
        Ok(text) if text == c.settings => {}
        Ok(_) => {
            return Err(RunError::Output(format!(
                "{}: differs from the case the checkpoint was taken with; a resumed run continues that case (resume --set changes {}); restore the file or start a new run",
                settings_path.display(),
                RESUME_KEYS.join(", ")
            )));
        }
        Err(e) => {
            return Err(RunError::Output(format!(
                "{}: {e}: a run folder holds the settings its checkpoint was taken with",
                settings_path.display()
            )));
        }
    }
    let name = settings_path.display().to_string();
    let case = crate::case::parse_settings(&name, &c.settings, overrides)
        .map_err(|e| RunError::Output(e.to_string()))?;
    if rank == 0 {
        check_writable(dir)?;
    }
    let old_interval = {
        let old = crate::case::parse_settings(&name, &c.settings, &[])
            .map_err(|e| RunError::Output(e.to_string()))?;
        old.checkpoint_interval()
    };
    Ok(Loaded {
        case,
        checkpoint: c,
        old_interval,
        path,
    })
}

/// [`resume`] over `ranks`, each from its own part of the checkpoint (taken
/// over as many ranks); rank 0 alone touches the folder's other files.
pub fn resume_over(
    dir: &Path,
    overrides: &[Override],
    show: Progress,
    ranks: Box<dyn Ranks>,
) -> Result<Summary, RunError> {
    let (rank, size) = (ranks.rank(), ranks.size());
    let loaded = load_checkpoint(dir, overrides, rank, size);
    // Every rank stops if one cannot resume, or if the parts are of
    // different steps (a run stopped while they were being written).
    let mine = match &loaded {
        Ok(l) => Ok(l.checkpoint.state.step),
        Err(e) => Err(e.to_string()),
    };
    let all: Vec<Result<u64, String>> = (ranks
        .all_gather(postcard::to_allocvec(&mine).expect("encodes"))
        .iter())
    .map(|b| postcard::from_bytes(b).expect("a rank's answer decodes"))
    .collect();
    let failed = all
        .iter()
        .enumerate()
        .find_map(|(r, a)| a.as_ref().err().map(|e| (r, e)));
    let loaded = match (loaded, failed) {
        (Err(e), _) => return Err(e),
        (Ok(_), Some((r, e))) => return Err(RunError::Output(format!("rank {r}: {e}"))),
        (Ok(l), None) => l,
    };
    if let Some(steps) = Some(all.iter().flatten().collect::<Vec<_>>())
        .filter(|s| s.windows(2).any(|w| w[0] != w[1]))
    {
        return Err(RunError::Output(format!(
            "{}: the ranks' checkpoints are of different steps ({steps:?}): the run stopped while writing them; resume needs one step's",
            dir.display()
        )));
    }
    let Loaded {
        case,
        checkpoint: c,
        old_interval,
        path,
    } = loaded;
    let mut sim = Simulation::try_new(case).map_err(RunError::Output)?;
    match &c.part {
        Some(part) => sim.restore_partition(ranks, part, c.state),
        None => sim.restore(c.state),
    }
    .map_err(|e| RunError::Output(format!("{}: {e}", path.display())))?;
    let end = sim.case.simulation.end_time;
    if end < sim.state.time {
        return Err(RunError::Output(format!(
            "simulation.end_time = {end} s lies before the checkpoint's t = {:.6} s (step {}): nothing to run; give a later end",
            sim.state.time, sim.state.step
        )));
    }
    let mut progress = c.run;
    let every = sim.case.checkpoint_interval();
    if every != old_interval {
        progress.next_checkpoint = every.map(|e| next_multiple(sim.state.time, e));
    }
    let settings_path = dir.join("settings.toml");
    if rank == 0 {
        // Snapshots after the checkpoint are written again (the same, unless
        // --set changed the run); a diagnosis of a stop after it is stale.
        remove_snapshots_after(dir, sim.state.step)?;
        let _ = std::fs::remove_file(dir.join("diagnosis.txt"));
    }
    let settings = if overrides.is_empty() {
        c.settings
    } else {
        // The checkpoint first, then the settings it now names: a resume
        // stopped between the two renames finds them differing and says so.
        let s = resolved_settings(&sim);
        checkpoint::write(&path, &encode(&sim, &s, &progress))?;
        if rank == 0 {
            io::write_atomic(&settings_path, |w| w.write_all(s.as_bytes()))?;
        }
        s
    };
    if rank == 0 {
        for w in dt_warnings(&sim) {
            eprintln!("warning: {w}");
        }
    }
    let from = (sim.state.step, sim.state.time);
    let show = if rank == 0 { show } else { Progress::Quiet };
    drive(sim, settings, progress, dir, show, Some(from), None)
}

fn encode(sim: &Simulation, settings: &str, p: &RunProgress) -> checkpoint::Encoded {
    checkpoint::encode(&Checkpoint {
        sphdem_version: env!("CARGO_PKG_VERSION").to_string(),
        settings: settings.to_string(),
        state: sim.save(),
        run: p.clone(),
        part: sim.save_partition(),
    })
}

/// The run loop, from a fresh start or a checkpoint.
/// Slack, in intervals, so an output falling due is not skipped by rounding.
const SLACK: f64 = 1e-9;

/// The next multiple of `interval` after `time`, counting a time within
/// the slack under a multiple as that multiple: a clock that sums dt lands
/// a hair under k x interval, which must not count as k - 1 (snapshots at
/// steps 40 and 41 with dt = 5e-5, issue 17).
fn next_multiple(time: f64, interval: f64) -> f64 {
    ((time / interval + SLACK).floor() + 1.0) * interval
}

fn drive(
    mut sim: Simulation,
    settings: String,
    mut p: RunProgress,
    out: &Path,
    show: Progress,
    resumed_from: Option<(u64, f64)>,
    max_steps: Option<u64>,
) -> Result<Summary, RunError> {
    let end = sim.case.simulation.end_time;
    let interval = sim.case.simulation.output_interval;
    let rank = sim.partition.as_ref().map_or(0, |p| p.rank());
    let every = sim.case.checkpoint_interval();
    // Over several ranks each writes its own part.
    let ckpt_path = out.join(checkpoint::file(rank));
    let bar = (show == Progress::Bar).then(progress_bar);
    // The first frame, before a step has been timed.
    let particles = sim.fluid_over_ranks();
    if let Some(b) = &bar {
        b.set_position((1000.0 * sim.state.time / end).min(1000.0) as u64);
        b.set_message(format!(
            "{:.4}/{end:.4} s  step {}  particles {}",
            sim.state.time, sim.state.step, particles
        ));
    }
    let mut last_line = Instant::now();
    let start = Instant::now();
    let (step0, snapshots0) = (sim.state.step, p.snapshots);
    let mut fluid_steps = 0.0;
    // The state of the last snapshot, when no checkpoint was written with
    // it: on an instability it becomes the checkpoint (the last good state).
    let mut good: Option<checkpoint::Encoded> = None;
    // (step, time) of the last good state on disk or in `good`.
    let mut good_at = resumed_from;
    let due = |time: f64, next: f64, interval: f64| time >= next - SLACK * interval;
    loop {
        let mut wrote = false;
        if due(sim.state.time, p.next_output, interval) {
            snapshot_whole(&mut sim, out, &mut p)?;
            wrote = true;
            p.next_output = next_multiple(sim.state.time, interval);
        }
        let periodic = match (every, p.next_checkpoint) {
            (Some(e), Some(next)) if due(sim.state.time, next, e) => {
                p.next_checkpoint = Some(next_multiple(sim.state.time, e));
                true
            }
            _ => false,
        };
        // Every rank stops at the same step.
        let stop = sim.any_over_ranks(STOP.load(Ordering::SeqCst));
        if periodic || stop {
            checkpoint::write(&ckpt_path, &encode(&sim, &settings, &p))?;
            good = None;
            good_at = Some((sim.state.step, sim.state.time));
        } else if wrote {
            good = Some(encode(&sim, &settings, &p));
            good_at = Some((sim.state.step, sim.state.time));
        }
        if stop {
            if let Some(b) = &bar {
                b.abandon();
            }
            return Err(RunError::Interrupted {
                step: sim.state.step,
                time: sim.state.time,
                checkpoint: ckpt_path,
            });
        }
        if sim.state.time >= end - 1e-12 * end
            || max_steps.is_some_and(|n| sim.state.step - step0 >= n)
        {
            break;
        }
        let before = sim.fluid_over_ranks() as f64;
        let left = end - sim.state.time;
        sim.cap_next_dt(Some(left));
        // The surface flag is only written out, so only snapshot steps compute it.
        let next_time = sim.state.time + sim.next_dt();
        sim.set_need_colour(due(next_time, p.next_output, interval) || next_time >= end);
        if let Err(e) = sim.step() {
            if let Some(b) = &bar {
                b.abandon();
            }
            if rank != 0 {
                // Rank 0 writes the diagnosis; each rank its last good part.
                if let Some(g) = good.take() {
                    checkpoint::write(&ckpt_path, &g)?;
                }
                return Err(RunError::Unstable(e, String::new()));
            }
            return Err(diagnose(e, good.take(), good_at, &ckpt_path, out)?);
        }
        fluid_steps += before;
        // Once, at the step that reaches the stage's end (which may be the
        // run's last).
        let reached = |t: f64| {
            t >= sim
                .case
                .settling
                .map_or(f64::MAX, |s| s.until * (1.0 - 1e-12))
        };
        if reached(sim.state.time) && !reached(sim.state.time - sim.state.dt) {
            // The stage's result: printed as the warnings are, also
            // where no bar is drawn.
            // Over several ranks, from the particles gathered to rank 0.
            let line = match sim.partition.is_some() {
                false => Some(settled(&sim)),
                true => sim.gather_fluid().map(|whole| {
                    let local = sim.hold_whole(whole);
                    let line = settled(&sim);
                    sim.release_whole(local);
                    line
                }),
            };
            match (&bar, line) {
                (Some(b), Some(line)) => b.suspend(|| eprintln!("{line}")),
                (None, Some(line)) => eprintln!("{line}"),
                (_, None) => {}
            }
        }
        let line_due =
            show == Progress::Lines && last_line.elapsed().as_secs_f64() >= PROGRESS_LINE_SECONDS;
        if bar.is_some() || line_due {
            let secs = start.elapsed().as_secs_f64().max(1e-9);
            let message = format!(
                "{:.4}/{:.4} s  step {}  particles {}  {:.0} steps/s  {:.2} M particle-steps/s",
                sim.state.time,
                end,
                sim.state.step,
                before,
                (sim.state.step - step0) as f64 / secs,
                fluid_steps / secs * 1e-6
            );
            if let Some(b) = &bar {
                b.set_position((1000.0 * sim.state.time / end).min(1000.0) as u64);
                b.set_message(message);
            } else {
                last_line = Instant::now();
                let t0 = resumed_from.map_or(0.0, |(_, t)| t);
                let done = (sim.state.time - t0) / (end - t0);
                let eta = if done > 0.0 {
                    secs * (1.0 - done) / done
                } else {
                    f64::NAN
                };
                eprintln!(
                    "t={message}  [{} elapsed, about {} left]",
                    clock(secs),
                    clock(eta)
                );
            }
        }
    }
    if p.last_written != Some(sim.state.step) {
        snapshot_whole(&mut sim, out, &mut p)?;
    }
    if let Some(b) = &bar {
        b.finish();
    }
    Ok(Summary {
        steps: sim.state.step,
        steps_taken: sim.state.step - step0,
        snapshots: (p.snapshots - snapshots0) as usize,
        wall_seconds: start.elapsed().as_secs_f64(),
        fluid_particle_steps: fluid_steps,
        resumed_from,
        mixing: p.diagnostics.mixing(&sim.case),
        traffic: sim.traffic_over_ranks(),
    })
}

/// What the settling stage left, per liquid: how far from rest it is.
fn settled(sim: &Simulation) -> String {
    let mut line = format!("settling ended at t = {:.4} s:", sim.state.time);
    for (a, phase) in sim.case.phases.iter().enumerate() {
        if phase.kind != crate::case::PhaseKind::Liquid {
            continue;
        }
        if let Some(r) = sim.rest(a) {
            line += &format!(
                " `{}` RMS speed {:.2e} m/s (largest {:.2e}), surface range {:.1} mm, still level {:.4} m, pressure off hydrostatic by {:.1} % ({:.2} times it);",
                phase.name,
                r.rms_speed,
                r.max_speed,
                1e3 * r.surface_range,
                r.level,
                100.0 * r.pressure_error,
                r.pressure_ratio
            );
        }
    }
    line
}

/// Seconds as h:mm:ss ("?" if unknown).
fn clock(secs: f64) -> String {
    if !secs.is_finite() {
        return "?".into();
    }
    let s = secs.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

/// The progress bar of a run: simulated time, step, particles, rates, ETA.
fn progress_bar() -> ProgressBar {
    let b = ProgressBar::new(1000);
    b.set_style(
        ProgressStyle::with_template("{bar:30} t={msg} [{elapsed_precise} < {eta_precise}]")
            .expect("valid template"),
    );
    b
}

/// A run stopped by the instability `e`: the last good state `good` (not
/// yet on disk) becomes the checkpoint, `diagnosis.txt` says what happened
/// and how to continue from the last good state, at `good_at`.
fn diagnose(
    e: Box<Instability>,
    good: Option<checkpoint::Encoded>,
    good_at: Option<(u64, f64)>,
    ckpt_path: &Path,
    out: &Path,
) -> Result<RunError, RunError> {
    let mut note = String::new();
    if let Some(g) = good {
        checkpoint::write(ckpt_path, &g)?;
    }
    if let Some((step, time)) = good_at {
        let dt = if e.dt > e.stable_dt {
            0.5 * e.stable_dt
        } else {
            0.5 * e.dt
        };
        // A dt of zero (or an unknown limit) is no advice: resume as it was.
        let set = if dt > 0.0 && dt.is_finite() {
            format!(" --set simulation.dt={dt:.3e}")
        } else {
            String::new()
        };
        write!(
            note,
            "  the last good state (step {step}, t = {time:.6} s) is in {}: continue from it with\n    sphdem resume {}{set}",
            ckpt_path.display(),
            out.display()
        )
        .unwrap();
    }
    let report = format!(
        "{e}\n{note}\n  last snapshot: see {}/diagnostics.csv\n",
        out.display()
    );
    io::write_atomic(&out.join("diagnosis.txt"), |w| {
        w.write_all(report.as_bytes())
    })?;
    Ok(RunError::Unstable(e, note))
}
