//! Checkpoints and `sphdem resume`: a resumed run writes what an
//! uninterrupted one writes, byte for byte; Ctrl-C stops with a checkpoint;
//! a cut, foreign or changed checkpoint is refused with a clear message.

mod common;

use common::{sphdem, stderr, tempdir};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Every file under `root`, relative, sorted.
fn files(root: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut out = Vec::new();
    walk(root, root, &mut out);
    out.sort();
    out
}

fn copy_tree(from: &Path, to: &Path) {
    for f in files(from) {
        let dest = to.join(&f);
        std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
        std::fs::copy(from.join(&f), dest).unwrap();
    }
}

/// The same files with the same bytes (only those `keep` accepts).
fn assert_same_tree(a: &Path, b: &Path, keep: impl Fn(&Path) -> bool) {
    let fa: Vec<_> = files(a).into_iter().filter(|f| keep(f)).collect();
    let fb: Vec<_> = files(b).into_iter().filter(|f| keep(f)).collect();
    assert_eq!(
        fa,
        fb,
        "the same files in {} and {}",
        a.display(),
        b.display()
    );
    assert!(fa.len() > 3);
    for f in &fa {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{} differs", f.display());
    }
}

/// The step number of a particle file (`water_000042.vtu`), if it is one.
fn step_of(file: &Path) -> Option<u64> {
    let stem = file.file_stem()?.to_str()?;
    stem.rsplit_once('_')?.1.parse().ok()
}

/// The jet tank of tests/common: seeding with its random spread, contact
/// sub-steps and buoyancy all carry state across the checkpoint.
fn jet_case(scheme: &str) -> String {
    common::jet_case(
        scheme,
        "end_time = 0.015\noutput_interval = 0.003\ndt = 1.5e-4",
    ) + "[output]\ncheckpoint_interval = 0.008\n"
}

/// A turning drum, half full: its walls move and are checkpointed.
const DRUM: &str = r#"
[simulation]
end_time = 0.01
output_interval = 0.0025
[kernel]
h = 0.0125
[domain]
min = [-0.07, -0.03, -0.07]
max = [0.07, 0.03, 0.07]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = 0.005
sound_speed = 10.0
viscosity = 1.0e-3
[[fill]]
phase = "water"
height = 0.0
[boundary]
shape = "drum"
[boundary.drum]
centre = [0.0, 0.0, 0.0]
axis = "y"
radius = 0.05
length = 0.03
angular_velocity = 3.0
[output]
checkpoint_interval = 0.006
"#;

#[test]
fn a_resumed_run_writes_what_an_uninterrupted_one_writes() {
    let dir = tempdir("resume-bits");
    let cases = [
        ("jet-wcsph", jet_case("wcsph")),
        ("jet-thesis", jet_case("thesis")),
        // The free-jet spread (the lance's default): its law is taken from
        // the case on resume, not from the checkpoint.
        (
            "jet-free",
            jet_case("wcsph").replace("speed_spread = 2.0\n", ""),
        ),
        ("drum", DRUM.to_string()),
        // The tracer and its probes: per-particle state and diagnostics
        // columns that must continue across the checkpoint.
        (
            "jet-tracer",
            jet_case("wcsph")
                + "[[tracer]]\nphase = \"water\"\nmin = [-0.09, -0.09, 0.0]\nmax = [0.0, 0.09, 0.06]\n[mixing]\nphase = \"water\"\nprobes = [[-0.03, 0.0, 0.03], [0.03, 0.0, 0.03]]\n",
        ),
        // The jet's gas dispersed in the water: the drag and its reaction.
        (
            "jet-dispersed",
            jet_case("wcsph")
                + "[[interaction]]\nphases = [\"water\", \"gas\"]\nmodel = \"dispersed\"\n",
        ),
    ];
    for (name, text) in cases {
        let case = dir.join(format!("{name}.toml"));
        std::fs::write(&case, text).unwrap();
        let whole = dir.join(format!("{name}-whole"));
        let o = sphdem(
            &[
                "run",
                case.to_str().unwrap(),
                "--out",
                whole.to_str().unwrap(),
                "--quiet",
            ],
            &dir,
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let ck = sphdem::run::checkpoint::read(&whole.join("checkpoint.bin")).unwrap();
        let last = std::fs::read_to_string(whole.join("diagnostics.csv")).unwrap();
        let last_step: u64 = last
            .lines()
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let at = ck.state.step;
        assert!(
            at > 0 && at < last_step,
            "{name}: the checkpoint ({at}) is mid-way (end at step {last_step})"
        );
        assert!(!ck.state.fluid[0].is_empty(), "{name}: a bath");
        if name == "drum" {
            assert!(ck.state.moving_walls.is_some(), "the drum's walls are kept");
        }
        if name.starts_with("jet") {
            assert!(
                ck.state.seeded[1] > 0,
                "{name}: the jet had seeded gas before the checkpoint"
            );
        }
        // The run as a crash would leave it: nothing after the checkpoint,
        // and the files it rewrites spoilt.
        let cut = dir.join(format!("{name}-resumed"));
        copy_tree(&whole, &cut);
        for f in files(&cut) {
            if step_of(&f).is_some_and(|s| s > at) {
                std::fs::remove_file(cut.join(&f)).unwrap();
            }
        }
        std::fs::write(cut.join("diagnostics.csv"), "spoilt").unwrap();
        for f in files(&cut) {
            if f.extension().is_some_and(|e| e == "pvd") {
                std::fs::write(cut.join(&f), "spoilt").unwrap();
            }
        }
        // On one thread, the whole run on all: the results do not depend on it.
        let o = sphdem(&["resume", cut.to_str().unwrap(), "--threads", "1"], &dir);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("resumed at step {at}")),
            "{}",
            stderr(&o)
        );
        assert_same_tree(&whole, &cut, |_| true);
        // A finished run resumes to nothing new.
        let o = sphdem(&["resume", cut.to_str().unwrap(), "--quiet"], &dir);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert_same_tree(&whole, &cut, |_| true);
    }
}

#[test]
fn a_cut_foreign_or_changed_checkpoint_is_refused() {
    let dir = tempdir("resume-refuse");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let out = dir.join("run");
    let o = sphdem(
        &[
            "run",
            "dam-break.toml",
            "--out",
            "run",
            "--quiet",
            "--set",
            "simulation.end_time=0.0005",
            "--set",
            "simulation.output_interval=0.00025",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let ck = out.join("checkpoint.bin");
    let good = std::fs::read(&ck).unwrap();
    let settings = std::fs::read_to_string(out.join("settings.toml")).unwrap();
    assert!(
        settings.contains("checkpoint_interval = 0.00025"),
        "{settings}"
    );
    let refused = |want: &str| {
        let o = sphdem(&["resume", "run"], &dir);
        assert_eq!(o.status.code(), Some(2), "{want}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(want) && stderr(&o).contains("checkpoint"),
            "`{want}` in {}",
            stderr(&o)
        );
    };
    std::fs::write(&ck, &good[..good.len() / 2]).unwrap();
    refused("truncated");
    std::fs::write(&ck, b"x,y,z\n0,0,0\n").unwrap();
    refused("not a sphdem checkpoint");
    let mut flipped = good.clone();
    let k = flipped.len() - 10;
    flipped[k] ^= 1;
    std::fs::write(&ck, &flipped).unwrap();
    refused("checksum");
    let mut newer = good.clone();
    newer[8] = 99;
    std::fs::write(&ck, &newer).unwrap();
    refused("version 99");
    std::fs::write(&ck, &good).unwrap();
    std::fs::write(
        out.join("settings.toml"),
        settings.replace("cfl = 0.2", "cfl = 0.1"),
    )
    .unwrap();
    refused("differs from the case");
    std::fs::write(out.join("settings.toml"), &settings).unwrap();
    let o = sphdem(&["resume", "run", "--set", "phase.0.viscosity=1"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("resume can only change"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_file(&ck).unwrap();
    refused("no checkpoint");
    assert_eq!(
        std::fs::read_to_string(out.join("settings.toml")).unwrap(),
        settings
    );
}

#[test]
fn sigint_stops_at_the_end_of_a_step_with_a_checkpoint_to_resume() {
    let dir = tempdir("resume-sigint");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let common = [
        "--quiet",
        "--set",
        "simulation.output_interval=0.0002",
        "--set",
        "output.checkpoint_interval=off",
    ];
    let mut args = vec!["run", "dam-break.toml", "--out", "stopped"];
    args.extend(common);
    args.extend(["--set", "simulation.end_time=10.0"]);
    let child = Command::new(env!("CARGO_BIN_EXE_sphdem"))
        .args(&args)
        .current_dir(&dir)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The first snapshot is written: the run is stepping.
    let first = dir.join("stopped/diagnostics.csv");
    let t0 = Instant::now();
    while !first.exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "the run started");
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let o = child.wait_with_output().unwrap();
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{msg}");
    assert!(msg.contains("sphdem resume"), "{msg}");
    let ck = sphdem::run::checkpoint::read(&dir.join("stopped/checkpoint.bin")).unwrap();
    assert!(
        msg.contains(&format!("interrupted at step {} ", ck.state.step)),
        "{msg}"
    );
    // Resume to a little later, and run the same span without a stop.
    let end = format!("simulation.end_time={}", ck.state.time + 0.0006);
    let o = sphdem(&["resume", "stopped", "--quiet", "--set", &end], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut args = vec!["run", "dam-break.toml", "--out", "whole"];
    args.extend(common);
    args.extend(["--set", &end]);
    let o = sphdem(&args, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    // The outputs: snapshots, their series and the diagnostics (settings.toml
    // says end_time, and the checkpoints were taken at other steps).
    assert_same_tree(&dir.join("whole"), &dir.join("stopped"), |f| {
        f.starts_with("csv") || f.starts_with("vtu") || f == Path::new("diagnostics.csv")
    });
}

/// A checkpoint written before the redesign (by 2d21794, the head-on
/// steel-oxygen pair of the validation suite in the thesis scheme, then
/// called "seed", stopped at step 20) still loads, and the resumed run ends
/// where this sphdem's own uninterrupted run of the same case ends, to the
/// byte.
#[test]
fn a_checkpoint_from_before_the_redesign_resumes_to_the_same_result() {
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/checkpoint-2d21794");
    let dir = tempdir("old-checkpoint");
    copy_tree(&fixture, &dir.join("old"));
    let end = "simulation.end_time=0.02";
    let o = sphdem(&["resume", "old", "--set", end, "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let case = fixture.join("settings.toml");
    let o = sphdem(
        &[
            "run",
            case.to_str().unwrap(),
            "--out",
            "new",
            "--set",
            end,
            "--quiet",
            "--no-preview",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for phase in ["steel", "oxygen"] {
        let file = format!("csv/{phase}_000040.csv");
        let (old, new) = (dir.join("old").join(&file), dir.join("new").join(&file));
        assert_eq!(
            std::fs::read(&old).unwrap(),
            std::fs::read(&new).unwrap(),
            "{file}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
