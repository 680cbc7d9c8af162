//! `sphdem bench`: throughput on a named case, an example or a case file.

use super::{Failure, check_size, launched, load, set_threads, warn_oversubscribed};
use clap::Args;
use sphdem::case::{self, Override};
use sphdem::{bench, examples};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct BenchArgs {
    /// Bench case, example name or case file (default converter-thesis).
    case: Option<String>,
    /// Override a key, as for `run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Steps timed (after the set-up and one warm-up step, which are not).
    #[arg(long, default_value_t = 50)]
    steps: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Rescale the resolution to about this many fluid particles (at least 1).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    particles: Option<u64>,
    /// Run even if the case's estimated memory exceeds what is free.
    #[arg(long)]
    no_memory_check: bool,
    /// Append the result row to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
}

pub fn bench(a: BenchArgs) -> Result<(), Failure> {
    let BenchArgs {
        case,
        set,
        steps,
        threads,
        particles,
        no_memory_check,
        csv,
    } = a;
    let ranks = launched()?;
    set_threads(threads)?;
    warn_oversubscribed(ranks.as_ref());
    let root = ranks.rank() == 0;
    let name = case.unwrap_or_else(|| "converter-thesis".into());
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
    if let Some(n) = particles.map(|n| n as usize).or(scale) {
        bench::scale_to(&mut c, n).map_err(Failure::BadInput)?;
    }
    check_size(Path::new(&name), &c, no_memory_check)?;
    let scratch = std::env::temp_dir().join(format!("sphdem-bench-{}", std::process::id()));
    let r = bench::run(&name, c, steps, &scratch, ranks).map_err(Failure::BadInput)?;
    if root {
        print_result(&r);
        if let Some(path) = csv {
            append_row(&path, &r)?;
        }
    }
    Ok(())
}

/// The result of a bench run, as `sphdem bench` prints it.
fn print_result(r: &bench::BenchResult) {
    if r.ranks > 1 {
        println!("over {} ranks of {} threads each", r.ranks, r.threads);
    }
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
}

/// Appends the result row to the CSV file `path` (its header first when new).
fn append_row(path: &Path, r: &bench::BenchResult) -> Result<(), Failure> {
    let exists = path.exists();
    let mut text = if exists {
        std::fs::read_to_string(path).map_err(|e| Failure::Other(e.to_string()))?
    } else {
        format!("{}\n", bench::CSV_HEADER)
    };
    text.push_str(&r.csv_row());
    text.push('\n');
    sphdem::io::write_atomic(path, |w| std::io::Write::write_all(w, text.as_bytes()))
        .map_err(|e| Failure::Other(e.to_string()))?;
    Ok(())
}
