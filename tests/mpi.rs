//! Over MPI (the `mpi` feature; `.ci/run` installs Open MPI): a run under
//! `mpirun -np 1..4` writes the same files, byte for byte, as one process
//! (issue 18).
#![cfg(feature = "mpi")]

mod common;

use std::path::Path;
use std::process::{Command, Output};

/// `sphdem args` in `dir` under `mpirun -np ranks`.
fn mpirun_command(ranks: usize, args: &[&str], dir: &Path) -> Command {
    let mut c = Command::new("mpirun");
    c.args(["--allow-run-as-root", "--oversubscribe", "-np"])
        .arg(ranks.to_string())
        .arg(env!("CARGO_BIN_EXE_sphdem"))
        .args(args)
        .current_dir(dir);
    c
}

fn mpirun(ranks: usize, args: &[&str], dir: &Path) -> Output {
    mpirun_command(ranks, args, dir)
        .output()
        .expect("mpirun runs (Open MPI's openmpi-bin)")
}

fn as_strs(v: &[String]) -> Vec<&str> {
    v.iter().map(|s| s.as_str()).collect()
}

/// A test's own folder holding the dam-break example's case file.
fn dam_break_folder(name: &str) -> std::path::PathBuf {
    example_folder(name, "dam-break")
}

/// A test's own folder holding `example`'s case file.
fn example_folder(name: &str, example: &str) -> std::path::PathBuf {
    let dir = common::tempdir(name);
    assert!(
        common::sphdem(&["init", example, "."], &dir)
            .status
            .success()
    );
    dir
}

#[test]
fn a_dam_break_over_one_to_four_mpi_ranks_writes_one_process_files() {
    let dir = dam_break_folder("mpi-dam-break");
    let run = |out: &str, threads: &str| {
        [
            "run",
            "dam-break.toml",
            "--out",
            out,
            "--threads",
            threads,
            "--max-steps",
            "150",
            "--set",
            "block.0.velocity=[1.0, 0.0, 0.0]",
            "--quiet",
            "--no-preview",
        ]
        .map(String::from)
    };
    let args = run("one", "1");
    let one = common::sphdem(&args.iter().map(|s| s.as_str()).collect::<Vec<_>>(), &dir);
    assert!(one.status.success(), "{}", common::stderr(&one));
    for (ranks, threads) in [(1, "1"), (2, "1"), (3, "1"), (4, "1"), (2, "2")] {
        let out = format!("mpi{ranks}x{threads}");
        let args = run(&out, threads);
        let o = mpirun(
            ranks,
            &args.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            &dir,
        );
        assert!(o.status.success(), "{ranks} ranks: {}", common::stderr(&o));
        let files = common::same_run_files(&dir.join("one"), &dir.join(&out))
            .unwrap_or_else(|e| panic!("{ranks} ranks x {threads} threads: {e}"));
        assert!(files > 5, "{files} files compared");
    }
}

#[test]
fn the_water_model_converter_over_mpi_ranks_writes_one_process_files() {
    // Its lance on the axis, where the cuts of 2 and 4 ranks lie, lowered so that
    // the jet digs its cavity within the run: seeding, DEM contacts and
    // buoyancy across the cuts, and the cavity measured from the gathered
    // particles (diagnostics.csv).
    let dir = example_folder("mpi-converter-water", "converter-water");
    let run = |out: &str| -> Vec<String> {
        [
            "run",
            "converter-water.toml",
            "--out",
            out,
            "--threads",
            "1",
            "--max-steps",
            "150",
            "--set",
            "lance.0.height=0.08",
            "--set",
            "simulation.output_interval=0.005",
            "--quiet",
            "--no-preview",
        ]
        .map(String::from)
        .to_vec()
    };
    let one = common::sphdem(&as_strs(&run("one")), &dir);
    assert!(one.status.success(), "{}", common::stderr(&one));
    // 2 and 4 ranks cut through the exit; 3 matched too at stop 35 and is
    // left out for CI's time (each run over 3 or 4 processes on 2 cores
    // waits for the others).
    for ranks in [2, 4] {
        let out = format!("mpi{ranks}");
        let o = mpirun(ranks, &as_strs(&run(&out)), &dir);
        assert!(o.status.success(), "{ranks} ranks: {}", common::stderr(&o));
        let files = common::same_run_files(&dir.join("one"), &dir.join(&out))
            .unwrap_or_else(|e| panic!("{ranks} ranks: {e}"));
        assert!(files > 10, "{files} files compared");
    }
}

#[test]
fn a_run_over_two_mpi_ranks_resumes_over_two_and_not_on_one_process() {
    let dir = dam_break_folder("mpi-resume");
    let first = [
        "run",
        "dam-break.toml",
        "--out",
        "two",
        "--threads",
        "1",
        "--set",
        "simulation.end_time=0.003",
        "--quiet",
        "--no-preview",
    ];
    let o = mpirun(2, &first, &dir);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let later = [
        "resume",
        "two",
        "--set",
        "simulation.end_time=0.006",
        "--quiet",
        "--no-preview",
    ];
    let alone = common::sphdem(&later, &dir);
    assert_eq!(alone.status.code(), Some(2), "{}", common::stderr(&alone));
    assert!(
        common::stderr(&alone).contains("mpirun -np 2"),
        "{}",
        common::stderr(&alone)
    );
    let o = mpirun(2, &later, &dir);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let steps = std::fs::read_to_string(dir.join("two/diagnostics.csv")).unwrap();
    assert!(steps.lines().last().unwrap().contains(",0.006,"), "{steps}");
}

/// SIGUSR1 to mpirun, which Open MPI forwards to every rank, stops them
/// all at the end of the same step with their checkpoints (exit 130).
#[test]
fn sigusr1_to_mpirun_stops_every_rank_with_its_checkpoint() {
    let dir = dam_break_folder("mpi-sigusr1");
    let args = [
        "run",
        "dam-break.toml",
        "--out",
        "two",
        "--threads",
        "1",
        "--quiet",
        "--no-preview",
    ];
    let child = mpirun_command(2, &args, &dir)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("mpirun runs");
    // Under way once its second snapshot is on disk.
    let start = std::time::Instant::now();
    while std::fs::read_dir(dir.join("two/csv")).map_or(0, |d| d.count()) < 3 {
        assert!(
            start.elapsed().as_secs() < 120,
            "no snapshot after 2 minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGUSR1) }, 0);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("mpirun -np 2 sphdem resume"), "{err}");
    let part = |f: &str| std::fs::read(dir.join("two").join(f)).map(|b| b.len());
    assert!(part("checkpoint.bin").is_ok() && part("checkpoint.rank1.bin").is_ok());
}
