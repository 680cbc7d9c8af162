//! The command line: bad input, outputs, formats.

mod common;

use common::vtu::{read_pvd, read_vtu};
use common::{sphdem, stderr, tempdir};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small case to corrupt: dam-break with one key replaced.
fn write_case(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = sphdem::examples::find("dam-break").unwrap();
    assert!(text.contains(from), "the example holds `{from}`");
    let path = dir.join("case.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .position(|l| l.contains(needle))
        .unwrap()
        + 1
}

#[test]
fn bad_input_is_exit_2_with_file_line_and_key_and_writes_nothing() {
    let dir = tempdir("bad");
    let cases = [
        (
            "rest_density = 1000.0",
            "rest_density = -5.0",
            "phase.0.rest_density",
            "rest_density = -5.0",
        ),
        (
            "cfl = 0.2",
            "cfl = 0.2\nbogus_key = 1",
            "bogus_key",
            "bogus_key = 1",
        ),
        (
            "end_time = 0.2 ",
            "end_time = \"soon\" ",
            "end_time",
            "end_time = \"soon\"",
        ),
        ("h = 0.00714375", "h = 0.001", "kernel.h", "h = 0.001"),
        (
            "max = [0.05715, 0.02286, 0.1143]",
            "max = [0.9, 0.02286, 0.1143]",
            "block.0.max",
            "max = [0.9, 0.02286, 0.1143]",
        ),
        (
            "phase = \"water\"",
            "phase = \"steel\"",
            "block.0.phase",
            "phase = \"steel\"",
        ),
        (
            "format = [\"vtu\", \"csv\"]",
            "format = [\"vtu\", \"xml\"]",
            "output.format",
            "format = [\"vtu\", \"xml\"]",
        ),
        (
            "[output]",
            "[output]\nphases = [\"steel\"]",
            "output.phases",
            "phases = [\"steel\"]",
        ),
        (
            "[output]",
            "[output]\nfields = [\"temperature\"]",
            "output.fields",
            "fields = [\"temperature\"]",
        ),
        (
            "[output]",
            "[output]\ncheckpoint_interval = -1.0",
            "output.checkpoint_interval",
            "checkpoint_interval = -1.0",
        ),
    ];
    for (from, to, key, line_text) in cases {
        let path = write_case(&dir, from, to);
        let out = dir.join("out");
        let o = sphdem(
            &[
                "run",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ],
            &dir,
        );
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{key}: {msg}");
        let line = line_of(&path, line_text);
        assert!(
            msg.contains(&format!("case.toml:{line}:")),
            "{key}: names file and line {line}: {msg}"
        );
        assert!(
            msg.contains(key.rsplit('.').next().unwrap()),
            "{key}: names the key: {msg}"
        );
        assert!(!out.exists(), "{key}: nothing written");
        let c = sphdem(&["check", path.to_str().unwrap()], &dir);
        assert_eq!(c.status.code(), Some(2), "check {key}");
    }
    // A bad --set names the override.
    let path = write_case(&dir, "cfl = 0.2", "cfl = 0.2");
    for (set, want) in [
        ("phase.0.viscosity=-1", "phase.0.viscosity"),
        ("simulation.nope=1", "nope"),
        ("phase.7.viscosity=1", "out of range"),
        ("novalue", "KEY=VALUE"),
    ] {
        let o = sphdem(&["check", path.to_str().unwrap(), "--set", set], &dir);
        assert_eq!(o.status.code(), Some(2), "{set}");
        assert!(
            stderr(&o).contains("--set") && stderr(&o).contains(want),
            "{set}: {}",
            stderr(&o)
        );
    }
    let o = sphdem(&["check", "missing.toml"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.toml"));
}

/// A fixed dt that divides the output interval writes one snapshot per
/// interval, whatever the clock's round-off (issue 17: dt = 5e-5 wrote 35
/// rows instead of 21, snapshots at steps 40 and 41, 100 and 101, ...).
#[test]
fn a_fixed_time_step_writes_one_snapshot_per_interval() {
    let dir = tempdir("fixed-dt");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let o = sphdem(
        &[
            "run",
            "dam-break.toml",
            "--set",
            "simulation.dt=5e-5",
            "--set",
            "simulation.end_time=0.02",
            "--set",
            "simulation.output_interval=0.001",
            "--set",
            "output.format=[\"csv\"]",
            "--no-preview",
            "--quiet",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let diag = std::fs::read_to_string(dir.join("runs/dam-break/diagnostics.csv")).unwrap();
    let steps: Vec<u64> = diag
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let expected: Vec<u64> = (0..=20).map(|k| 20 * k).collect();
    assert_eq!(steps, expected, "one snapshot every 20 steps of 5e-5 s");
}

/// The last step lands on `end_time` instead of passing it (issue 17:
/// `end_time = 1e-9` ran a whole step of about 2.7e-5 s).
#[test]
fn the_last_step_ends_at_the_end_time() {
    let dir = tempdir("end-time");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    for end in ["1e-9", "0.0123"] {
        let o = sphdem(
            &[
                "run",
                "dam-break.toml",
                "--set",
                &format!("simulation.end_time={end}"),
                "--set",
                "output.format=[\"csv\"]",
                "--no-preview",
                "--quiet",
                "--force",
            ],
            &dir,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let diag = std::fs::read_to_string(dir.join("runs/dam-break/diagnostics.csv")).unwrap();
        let last = diag.lines().last().unwrap();
        let time: f64 = last.split(',').nth(1).unwrap().parse().unwrap();
        let want: f64 = end.parse().unwrap();
        assert!(
            (time - want).abs() <= 1e-12 * want,
            "end {end}: last row {last}"
        );
    }
}

#[test]
fn run_writes_the_documented_outputs_and_refuses_to_overwrite() {
    let dir = tempdir("run");
    let o = sphdem(&["init", "dam-break", "."], &dir);
    assert!(o.status.success());
    let args = [
        "run",
        "dam-break.toml",
        "--set",
        "simulation.end_time=0.002",
        "--set",
        "simulation.output_interval=0.001",
        "--set",
        "output.format=[\"vtu\", \"csv\", \"vtk\"]",
        "--quiet",
    ];
    let o = sphdem(&args, &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.join("runs/dam-break");
    let settings = std::fs::read_to_string(out.join("settings.toml")).unwrap();
    assert!(
        settings.contains("end_time = 0.002") && settings.contains("mass = "),
        "resolved settings: {settings}"
    );
    let diag = std::fs::read_to_string(out.join("diagnostics.csv")).unwrap();
    let mut lines = diag.lines();
    assert_eq!(
        lines.next().unwrap(),
        "step,time,dt,n_water,n_deleted,n_deleted_water,n_seeded_water,n_leaked_water,kinetic_energy_water,kinetic_energy,max_speed,dem_substeps"
    );
    assert_eq!(lines.count(), 3, "snapshots at t = 0, 0.001, 0.002");
    assert!(out.join("csv/boundary.csv").exists());
    let csvs: Vec<_> = std::fs::read_dir(out.join("csv"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(csvs.iter().any(|n| n == "water_000000.csv"));
    // CSV numbers read back exactly; VTK parses with the right counts.
    let first = sphdem::io::read_particle_csv(&out.join("csv/water_000000.csv")).unwrap();
    assert_eq!(first.len(), 6400);
    assert_eq!(
        first[0].pos,
        [0.0028575 / 2.0, 0.0028575 / 2.0, 0.0028575 / 2.0]
    );
    check_vtk(&out.join("vtk/water_000000.vtk"), 6400);
    // The VTU of every snapshot holds what its CSV holds, bit for bit.
    let series = read_pvd(&out.join("vtu/water.pvd"));
    assert_eq!(series.len(), 3);
    for (_, file) in &series {
        let vtu = read_vtu(&out.join("vtu").join(file));
        let csv =
            sphdem::io::read_particle_csv(&out.join("csv").join(file.replace(".vtu", ".csv")))
                .unwrap();
        let points = vtu.get("Points").f64s();
        let vel = vtu.get("velocity").f64s();
        let rho = vtu.get("density").f64s();
        assert_eq!(vtu.n_points, csv.len());
        for (i, row) in csv.iter().enumerate() {
            assert_eq!(row.pos[..], points[3 * i..3 * i + 3]);
            assert_eq!(row.vel[..], vel[3 * i..3 * i + 3]);
            assert_eq!(row.density, Some(rho[i]));
        }
    }
    let walls = read_vtu(&out.join("vtu/boundary.vtu"));
    let walls_csv = std::fs::read_to_string(out.join("csv/boundary.csv")).unwrap();
    assert_eq!(walls.n_points + 1, walls_csv.lines().count());
    for sub in ["", "csv", "vtu", "vtk"] {
        assert!(
            !out.join(sub).read_dir().unwrap().any(|e| e
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".tmp")),
            "no temporary file left in {sub}"
        );
    }
    // A second run into the same folder is refused without --force, and
    // leaves it as it was.
    let before = std::fs::read(out.join("diagnostics.csv")).unwrap();
    let checkpoint = std::fs::read(out.join("checkpoint.bin")).unwrap();
    let o = sphdem(&args, &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"));
    assert_eq!(std::fs::read(out.join("diagnostics.csv")).unwrap(), before);
    assert_eq!(
        std::fs::read(out.join("checkpoint.bin")).unwrap(),
        checkpoint
    );
    assert!(out.join("csv/water_000000.csv").exists());
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(sphdem(&forced, &dir).status.success());
}

/// Parses the legacy binary VTK sphdem writes: header keywords, counts and
/// the byte length of every block.
fn check_vtk(path: &Path, n: usize) {
    let bytes = std::fs::read(path).unwrap();
    let mut pos = 0;
    let next_line = |pos: &mut usize| {
        let end = bytes[*pos..].iter().position(|&b| b == b'\n').unwrap() + *pos;
        let line = String::from_utf8(bytes[*pos..end].to_vec()).unwrap();
        *pos = end + 1;
        line
    };
    assert_eq!(next_line(&mut pos), "# vtk DataFile Version 3.0");
    next_line(&mut pos);
    assert_eq!(next_line(&mut pos), "BINARY");
    assert_eq!(next_line(&mut pos), "DATASET POLYDATA");
    assert_eq!(next_line(&mut pos), format!("POINTS {n} float"));
    let x0 = f32::from_be_bytes(bytes[pos..pos + 4].try_into().unwrap());
    assert!((x0 - 0.0014287).abs() < 1e-6);
    pos += 12 * n + 1;
    assert_eq!(next_line(&mut pos), format!("VERTICES {n} {}", 2 * n));
    pos += 8 * n + 1;
    assert_eq!(next_line(&mut pos), format!("POINT_DATA {n}"));
    for (header, width) in [
        ("VECTORS velocity float", 12),
        ("VECTORS acceleration float", 12),
        ("SCALARS density float 1", 4),
        ("SCALARS pressure float 1", 4),
        ("SCALARS surface float 1", 4),
    ] {
        assert_eq!(next_line(&mut pos), header);
        if header.starts_with("SCALARS") {
            assert_eq!(next_line(&mut pos), "LOOKUP_TABLE default");
        }
        pos += width * n + 1;
    }
    assert_eq!(pos, bytes.len());
}

#[test]
fn init_lists_examples_and_check_reports_limits() {
    let dir = tempdir("init");
    let o = sphdem(&["init", "--list"], &dir);
    let list = String::from_utf8_lossy(&o.stdout);
    assert!(list.contains("dam-break") && list.contains("droplet"));
    assert_eq!(sphdem(&["init", "nonsense"], &dir).status.code(), Some(2));
    assert!(sphdem(&["init", "droplet", "."], &dir).status.success());
    let o = sphdem(&["check", "droplet.toml"], &dir);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for want in [
        "8000 particles",
        "neighbours per fluid particle",
        "CFL",
        "viscous",
        "surface",
        "binding",
    ] {
        assert!(text.contains(want), "check prints {want}: {text}");
    }
    assert!(text.contains("of which sound speed"), "{text}");
    // An oversized fixed dt is flagged before the run: each limit it
    // exceeds, and an order of magnitude as a certain blow-up.
    let o = sphdem(
        &["check", "droplet.toml", "--set", "simulation.dt=0.01"],
        &dir,
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    for want in [
        "warning: the fixed dt = 1.000e-2 s exceeds the CFL (sound and flow speed) limit",
        "surface tension limit",
        "order of magnitude",
    ] {
        assert!(text.contains(want), "`{want}` in {text}");
    }
    let o = sphdem(
        &["check", "droplet.toml", "--set", "simulation.dt=1e-7"],
        &dir,
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("respects every limit") && !text.contains("exceeds"),
        "{text}"
    );
    // 1.5e7 steps of 8,000 particles: days, and check says so.
    assert!(text.contains("warning: the run would take about"), "{text}");
}

/// `check` warns of a surface tension outside the range where the
/// curvature CSF was measured to hold a drop (docs/validation.md, "Where
/// the curvature CSF holds"), naming the number and the way in; inside it
/// (the example as shipped: h = 3 dx, mu = 0.1 Pa s, c0 = 3 m/s) it says
/// nothing of it.
#[test]
fn check_warns_of_a_surface_tension_outside_its_measured_range() {
    let dir = tempdir("surface-range");
    assert!(sphdem(&["init", "droplet", "."], &dir).status.success());
    let check = |sets: &[&str]| {
        let mut args = vec!["check", "droplet.toml"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = sphdem(&args, &dir);
        assert!(o.status.success());
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let inside = check(&[]);
    assert!(!inside.contains("measured to hold a drop"), "{inside}");
    // h = 2.5 dx, mu / sqrt(1000 * 1 * 0.005) = 0.0089, 1000 * 1.5^2 *
    // 0.005 / 1 = 11.
    let outside = check(&[
        "kernel.h=0.0125",
        "phase.0.viscosity=0.02",
        "phase.0.sound_speed=1.5",
    ]);
    for want in [
        "kernel.h = 2.50 spacings is below the 3",
        "mu / sqrt(rho sigma dx) = 0.009, below the 0.014",
        "a spacing of 2.041e-3 m or less, or a viscosity of 3.130e-2 Pa s or more",
        "rho c0^2 dx / sigma = 11, below the 30",
        "2.449 m/s or more",
    ] {
        assert!(outside.contains(want), "check warns `{want}`: {outside}");
    }
}

#[test]
fn an_exploding_run_stops_with_exit_3_and_a_diagnosis() {
    let dir = tempdir("unstable");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let o = sphdem(
        &[
            "run",
            "dam-break.toml",
            "--quiet",
            "--set",
            "simulation.dt=0.002",
            "--set",
            "simulation.end_time=0.2",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let msg = stderr(&o);
    let warned = msg
        .find("warning: the fixed dt")
        .expect("warned before the run");
    assert!(warned < msg.find("unstable").unwrap(), "{msg}");
    let diagnosis = std::fs::read_to_string(dir.join("runs/dam-break/diagnosis.txt")).unwrap();
    for want in [
        "phase `water`",
        "violated: the CFL (sound and flow speed) limit",
        "suggestion",
        "the last good state (step 0,",
    ] {
        assert!(diagnosis.contains(want), "`{want}` in {diagnosis}");
    }
    // The last good state is a checkpoint: resume it with the suggested dt.
    let ck = sphdem::run::checkpoint::read(&dir.join("runs/dam-break/checkpoint.bin")).unwrap();
    assert_eq!(ck.state.step, 0);
    let resume = diagnosis
        .lines()
        .find(|l| l.trim_start().starts_with("sphdem resume"))
        .expect("the resume command");
    let dt = resume.rsplit_once("simulation.dt=").unwrap().1.trim();
    let o = sphdem(
        &[
            "resume",
            "runs/dam-break",
            "--quiet",
            "--set",
            &format!("simulation.dt={dt}"),
            "--set",
            "simulation.end_time=0.0003",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.join("runs/dam-break/diagnosis.txt").exists());
    let settings = std::fs::read_to_string(dir.join("runs/dam-break/settings.toml")).unwrap();
    assert!(
        settings.contains(&format!("dt = {}", dt.parse::<f64>().unwrap())),
        "{settings}"
    );
    let _ = std::fs::remove_dir_all(dir.join("runs"));
    let o = sphdem(
        &[
            "run",
            "dam-break.toml",
            "--quiet",
            "--set",
            "simulation.dt=0.002",
            "--set",
            "simulation.end_time=0.2",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(
        dir.join("runs/dam-break/csv/water_000000.csv").exists(),
        "earlier snapshots are kept"
    );
    // The series lists exactly the snapshots written before the stop.
    let vtu = dir.join("runs/dam-break/vtu");
    let series = read_pvd(&vtu.join("water.pvd"));
    let mut listed: Vec<String> = series.into_iter().map(|(_, f)| f).collect();
    let mut present: Vec<String> = std::fs::read_dir(&vtu)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("water_"))
        .collect();
    listed.sort();
    present.sort();
    assert!(!listed.is_empty());
    assert_eq!(listed, present);
}

/// Messages say what is allowed, in plain numbers (issue 17 item 9): an
/// untagged enum's error names its forms, a bare `key =` is a missing
/// value, and 3 x 0.025 prints 0.075, not 0.07500000000000001.
#[test]
fn messages_name_the_allowed_values_in_rounded_numbers() {
    let dir = tempdir("messages");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let text = std::fs::read_to_string(dir.join("dam-break.toml")).unwrap();
    let bare: String = text
        .lines()
        .map(|l| {
            if l.starts_with("end_time") {
                "end_time ="
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.join("bare.toml"), bare).unwrap();
    let cases: [(&[&str], &[&str]); 3] = [
        (
            &["check", "dam-break.toml", "--set", "simulation.dt=\"fast\""],
            &["simulation.dt", "a number, e.g. 5e-4", "\"auto\""],
        ),
        (
            &["check", "bare.toml"],
            &["bare.toml:", "simulation.end_time", "no value after `=`"],
        ),
        (
            &["check", "dam-break.toml", "--set", "kernel.h=0.025"],
            &["domain.periodic", "3 h = 0.075 m", "spans 0.02286"],
        ),
    ];
    for (args, wants) in cases {
        let o = sphdem(args, &dir);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        for w in wants {
            assert!(e.contains(w), "{args:?}: `{w}` in {e}");
        }
        assert!(!e.contains("untagged") && !e.contains("000000000"), "{e}");
    }
}

/// Also: particles that would double the mass somewhere are refused.
#[test]
fn bad_converter_input_names_file_line_and_key() {
    let dir = tempdir("conv");
    let base = sphdem::examples::find("dam-break").unwrap();
    // A malformed initial CSV: its file and line.
    std::fs::write(
        dir.join("bath.csv"),
        "x,y,z\n0.01,0.01,0.01\n0.02,oops,0.01\n",
    )
    .unwrap();
    // Particles that would double the mass (issue 17): a repeated row, a
    // row inside a block, a block over a block, a fill over a block.
    std::fs::write(
        dir.join("dup.csv"),
        "x,y,z\n0.1,0.01,0.05\n0.2,0.01,0.05\n0.1,0.01,0.05\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("inblock.csv"),
        "x,y,z\n0.2,0.01,0.05\n0.01,0.01,0.01\n",
    )
    .unwrap();
    let cases = [
        (
            "[[initial]]\nphase = \"water\"\nfile = \"bath.csv\"\n",
            vec!["bath.csv:3", "column `y`", "initial.0.file"],
        ),
        (
            "[[initial]]\nphase = \"water\"\nfile = \"dup.csv\"\n",
            vec!["dup.csv:4", "repeats line 2", "initial.0.file"],
        ),
        (
            "[[initial]]\nphase = \"water\"\nfile = \"inblock.csv\"\n",
            vec!["inblock.csv:3", "inside block 0", "initial.0.file"],
        ),
        (
            "[[block]]\nphase = \"water\"\nmin = [0.02, 0.0, 0.0]\nmax = [0.1, 0.02286, 0.05]\n",
            vec!["case.toml:", "block.1", "overlaps block 0"],
        ),
        (
            "[[fill]]\nphase = \"water\"\nheight = 0.05\n",
            vec!["case.toml:", "fill.0", "block 0"],
        ),
        (
            "[[lance]]\nphase = \"water\"\ntip_z = 0.1\nspeed = 7.0\nrate = 100.0\nmass_rate = 0.1\n",
            vec!["case.toml:", "lance.0"],
        ),
        (
            "[[lance]]\nphase = \"oxygen\"\ntip_z = 0.1\nspeed = 7.0\n",
            vec!["case.toml:", "lance.0.phase", "oxygen"],
        ),
    ];
    for (extra, wants) in cases {
        let path = dir.join("case.toml");
        std::fs::write(&path, format!("{base}\n{extra}")).unwrap();
        let o = sphdem(&["check", path.to_str().unwrap()], &dir);
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{extra}: {msg}");
        for w in wants {
            assert!(msg.contains(w), "{extra}: `{w}` in {msg}");
        }
    }
    let text = sphdem::examples::find("converter-water").unwrap();
    let path = dir.join("case.toml");
    std::fs::write(
        &path,
        text.replace("barrel_radius = 0.725", "barrel_radius = -1.0"),
    )
    .unwrap();
    let o = sphdem(&["check", path.to_str().unwrap()], &dir);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{msg}");
    assert!(msg.contains("boundary.converter.barrel_radius"), "{msg}");
    let line = line_of(&path, "barrel_radius = -1.0");
    assert!(msg.contains(&format!("case.toml:{line}:")), "{msg}");
}

#[test]
fn check_reports_the_interface_and_the_jet() {
    let dir = tempdir("convcheck");
    let o = sphdem(&["init", "converter-water", "."], &dir);
    assert!(o.status.success());
    let o = sphdem(&["check", "converter-water.toml"], &dir);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    for want in [
        "water - gas: Dem",
        "momentum flow M =",
        "J = ",
        "Banks-Chandrasekhara depth",
        "DEM contact",
        "sub-steps",
        "DEM reach",
    ] {
        assert!(out.contains(want), "`{want}` in {out}");
    }
    let o = sphdem(&["init", "--list"], &dir);
    let list = String::from_utf8_lossy(&o.stdout);
    for name in [
        "converter-water",
        "converter-water-lance",
        "converter-steel",
        "converter-steel-coarse",
        "converter-slag",
        "converter-thesis",
        "converter-fill",
        "ladle-water",
        "converter-water-combined",
    ] {
        assert!(list.contains(name), "{list}");
    }
}

/// `check` prints a row per nozzle of a real lance: where its inclined
/// axis lands (nozzle circle radius + h tan(theta)), its share of the
/// momentum flow and its band; a jet that meets the wall first is warned
/// of by name, and an inclination of 90 degrees is refused.
#[test]
fn check_prints_a_row_per_nozzle_and_warns_of_a_jet_that_meets_the_wall() {
    let dir = tempdir("lancecheck");
    assert!(
        sphdem(&["init", "converter-water-lance", "."], &dir)
            .status
            .success()
    );
    let o = sphdem(&["check", "converter-water-lance.toml"], &dir);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<&str> = out.lines().filter(|l| l.contains("12.00 deg")).collect();
    assert_eq!(rows.len(), 4, "{out}");
    let r = 0.025 + 0.3 * 12f64.to_radians().tan();
    assert!(
        rows[0].contains(&format!("(+{r:.4}, +0.0000)")),
        "{}",
        rows[0]
    );
    assert!(rows[1].contains(&format!("{:.4}", 0.3 / 12f64.to_radians().cos())));
    assert!(!out.contains("warning: lance"), "{out}");
    let o = sphdem(
        &[
            "check",
            "converter-water-lance.toml",
            "--set",
            "lance.0.inclination_deg=70",
        ],
        &dir,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    for k in 0..4 {
        assert!(
            out.contains(&format!(
                "warning: lance.0 nozzle {k}: its axis meets a wall"
            )),
            "{out}"
        );
    }
    let o = sphdem(
        &[
            "check",
            "converter-water-lance.toml",
            "--set",
            "lance.0.inclination_deg=90",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("inclination_deg"), "{}", stderr(&o));
}

/// A run with an inclined lance writes `nozzles.csv` (a row per nozzle:
/// where it lands, its share of M, its band), a depth column per nozzle in
/// diagnostics.csv, and `sphdem plot` draws those depths with the bands,
/// the profiles, and the depths' spectrum over the second half of the run.
#[test]
fn a_run_writes_each_nozzles_landing_and_depth_and_plot_draws_them() {
    let dir = tempdir("nozzles");
    let text = common::jet_case("wcsph", "end_time = 0.016\noutput_interval = 0.001")
        .replace("height = 0.03\n", "height = 0.03\ninclination_deg = 15.0\n");
    std::fs::write(dir.join("case.toml"), text).unwrap();
    let o = sphdem(&["run", "case.toml", "--out", "out", "--quiet"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let nozzles = std::fs::read_to_string(dir.join("out/nozzles.csv")).unwrap();
    let rows: Vec<Vec<&str>> = nozzles
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3, "{nozzles}");
    let header: Vec<&str> = nozzles.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        let (x, y) = (
            r[col("landing_x")].parse::<f64>().unwrap(),
            r[col("landing_y")].parse::<f64>().unwrap(),
        );
        let h: f64 = r[col("path")].parse::<f64>().unwrap() * 15f64.to_radians().cos();
        assert!(
            (x.hypot(y) - (0.02 + h * 15f64.to_radians().tan())).abs() < 1e-9,
            "{r:?}"
        );
        let (lo, hi): (f64, f64) = (
            r[col("depth_k6.4")].parse().unwrap(),
            r[col("depth_k7.8")].parse().unwrap(),
        );
        assert!(0.0 < lo && lo < hi, "{r:?}");
        assert_eq!(r[col("blocked")], "false");
    }
    let diag = std::fs::read_to_string(dir.join("out/diagnostics.csv")).unwrap();
    let head = diag.lines().next().unwrap();
    for k in 0..3 {
        assert!(
            head.contains(&format!(",cavity_depth_lance0_nozzle{k}")),
            "{head}"
        );
    }
    assert!(
        diag.lines()
            .skip(1)
            .all(|l| l.split(',').count() == head.split(',').count())
    );
    // A cavity profile per snapshot: rings from each landing point.
    let profiles = std::fs::read_dir(dir.join("out/cavity")).unwrap().count();
    assert_eq!(profiles, diag.lines().count() - 1);
    let p = std::fs::read_to_string(dir.join("out/cavity/profile_000000.csv")).unwrap();
    assert!(p.starts_with(
        "step,time,lance,nozzle,landing_x,landing_y,cavity_radius,cavity_volume,distance,depth\n"
    ));
    assert_eq!(p.lines().count(), 1 + 3 * 12, "{p}");
    let o = sphdem(&["plot", "out"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("out/plot_nozzle_depths.png").exists());
    assert!(dir.join("out/plot_cavity_profile.png").exists());
    assert!(dir.join("out/plot_cavity_spectrum.png").exists());
}

/// A case run by a relative path whose `[[initial]]` file is relative (the
/// user guide's fill-then-blow steps): `settings.toml` names the file so
/// that it resolves from anywhere, and `render` of the run works from
/// another folder (issue 17: it stored the path relative to the folder the
/// run started in, and `render RUN --step N` exited 2).
#[test]
fn a_relative_initial_file_resolves_from_the_run_folder_too() {
    let dir = tempdir("initial-relative");
    std::fs::create_dir_all(dir.join("cases/fill")).unwrap();
    std::fs::write(
        dir.join("cases/fill/bath.csv"),
        "x,y,z\n0.01,0.01,0.01\n0.013,0.01,0.01\n",
    )
    .unwrap();
    let text = sphdem::examples::find("dam-break").unwrap();
    let block = &text[text.find("[[block]]").unwrap()..];
    let end = block[1..].find("\n[").map_or(block.len(), |k| k + 1);
    let case = text.replacen(
        &block[..end],
        "[[initial]]\nphase = \"water\"\nfile = \"fill/bath.csv\"\n",
        1,
    );
    std::fs::write(dir.join("cases/restart.toml"), case).unwrap();
    let o = sphdem(
        &[
            "run",
            "cases/restart.toml",
            "--out",
            "runs/restart",
            "--set",
            "simulation.end_time=0.001",
            "--set",
            "output.format=[\"csv\"]",
            "--quiet",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("runs/restart/preview.png").exists(), "no preview");
    let settings = std::fs::read_to_string(dir.join("runs/restart/settings.toml")).unwrap();
    let named = settings
        .lines()
        .find_map(|l| l.strip_prefix("file = \""))
        .and_then(|l| l.strip_suffix('"'))
        .expect("settings.toml names the initial file");
    assert!(Path::new(named).is_absolute(), "{named}");
    assert!(Path::new(named).exists(), "{named}");
    let o = sphdem(&["render", "restart", "--step", "0"], &dir.join("runs"));
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A fixed dt so small that the run would never end is refused by `check`
/// and by `run` before anything is written, naming the key (issue 17:
/// `dt = 1e-300` was accepted and `check` called it fine); `check` prints
/// every case's estimated length.
#[test]
fn a_run_that_would_never_end_is_refused_and_check_estimates_the_length() {
    let dir = tempdir("never-end");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let o = sphdem(&["check", "dam-break.toml"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(text.contains("estimated at t = 0: 5600 steps"), "{text}");
    for cmd in ["check", "run"] {
        let o = sphdem(
            &[cmd, "dam-break.toml", "--set", "simulation.dt=1e-300"],
            &dir,
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {e}");
        assert!(
            e.contains("dam-break.toml") && e.contains("simulation.dt") && e.contains("never end"),
            "{cmd}: {e}"
        );
    }
    assert!(!dir.join("runs").exists(), "run wrote something");
    // Far more threads than cores: refused at once, not a stall.
    let o = sphdem(&["run", "dam-break.toml", "--threads", "100000"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--threads 100000"), "{}", stderr(&o));
    assert!(!dir.join("runs").exists(), "run wrote something");
}

/// A case too large for this machine's memory, or a nozzle too wide to
/// build, is refused at once with what it needs (issue 17: these allocated
/// until the process aborted, after up to 47 s and 6 GB).
#[test]
fn a_case_too_large_for_the_machine_is_refused_before_allocating() {
    let dir = tempdir("too-large");
    assert!(
        sphdem(&["init", "converter-water", "."], &dir)
            .status
            .success()
    );
    for (cmd, set, want) in [
        ("check", "phase.0.spacing=0.0005", "GB"),
        ("run", "phase.0.spacing=0.0005", "--no-memory-check"),
        ("check", "boundary.layers=100000", "wall particles"),
        (
            "run",
            "lance.0.nozzle_diameter=1000",
            "lance.0.nozzle_diameter",
        ),
    ] {
        let start = std::time::Instant::now();
        let o = sphdem(&[cmd, "converter-water.toml", "--set", set], &dir);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd} {set}: {e}");
        assert!(e.contains(want), "{cmd} {set}: {e}");
        assert!(
            start.elapsed().as_secs() < 20,
            "{cmd} {set} took {:?}",
            start.elapsed()
        );
    }
    let o = sphdem(
        &[
            "bench",
            "dam-break",
            "--particles",
            "100000000000",
            "--steps",
            "1",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("GB"), "{}", stderr(&o));
    let o = sphdem(&["bench", "dam-break", "--particles", "0"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.join("runs").exists(), "run wrote something");
}

/// Particles or sources the set-up would delete at step 0 are an error of
/// `check` and `run`, before anything is written (issue 17: `check` said
/// "valid" and the run deleted them).
#[test]
fn particles_and_sources_outside_the_domain_are_errors() {
    let dir = tempdir("setup-losses");
    assert!(
        sphdem(&["init", "converter-water", "."], &dir)
            .status
            .success()
    );
    let cases = [
        (
            "boundary.converter.barrel_radius=3.0",
            "223520 particles of `water` start outside the domain",
        ),
        ("fill.0.height=1.2", "outside the domain"),
        ("lance.0.axis=[5.0, 5.0]", "lance.0: nozzle 0's exit"),
    ];
    for (set, want) in cases {
        for cmd in ["check", "run"] {
            let o = sphdem(&[cmd, "converter-water.toml", "--set", set], &dir);
            let e = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{cmd} {set}: {e}");
            assert!(
                e.contains("converter-water.toml") && e.contains(want),
                "{cmd} {set}: {e}"
            );
        }
    }
    assert!(!dir.join("runs").exists(), "run wrote something");
}

/// Smaller defects of issue 17, item 8, each as it now answers.
#[test]
fn small_defects_of_the_hostile_pass_are_answered() {
    let dir = tempdir("small-defects");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    // `init` keeps an edited case file unless --force.
    let case = dir.join("dam-break.toml");
    let edited = std::fs::read_to_string(&case).unwrap() + "\n# mine\n";
    std::fs::write(&case, &edited).unwrap();
    let o = sphdem(&["init", "dam-break", "."], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&case).unwrap(), edited);
    assert!(
        sphdem(&["init", "dam-break", ".", "--force"], &dir)
            .status
            .success()
    );
    let short = [
        "--set",
        "simulation.end_time=0.002",
        "--set",
        "simulation.output_interval=0.001",
        "--set",
        "output.format=[\"csv\"]",
        "--quiet",
    ];
    // An output path that is a file is named as one, with or without --force.
    std::fs::write(dir.join("afile"), "x").unwrap();
    for force in [&[][..], &["--force"][..]] {
        let mut args = vec!["run", "dam-break.toml", "--out", "afile"];
        args.extend_from_slice(force);
        args.extend_from_slice(&short);
        let o = sphdem(&args, &dir);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("is a file, not a folder"),
            "{}",
            stderr(&o)
        );
    }
    // --force clears the old run's pictures.
    let mut args = vec!["run", "dam-break.toml"];
    args.extend_from_slice(&short);
    assert!(sphdem(&args, &dir).status.success());
    let out = dir.join("runs/dam-break");
    assert!(out.join("preview.png").exists());
    assert!(sphdem(&["plot", "runs/dam-break"], &dir).status.success());
    assert!(
        sphdem(&["render", "runs/dam-break", "--step", "0"], &dir)
            .status
            .success()
    );
    args.extend_from_slice(&["--force", "--no-preview"]);
    assert!(sphdem(&args, &dir).status.success());
    for old in ["preview.png", "plot_particles.png", "render"] {
        assert!(!out.join(old).exists(), "{old} left by the old run");
    }
    // `resume` refuses an end before the checkpoint, and takes --no-preview.
    let o = sphdem(
        &[
            "resume",
            "runs/dam-break",
            "--set",
            "simulation.end_time=0.001",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("lies before the checkpoint"),
        "{}",
        stderr(&o)
    );
    let o = sphdem(
        &[
            "resume",
            "runs/dam-break",
            "--set",
            "simulation.end_time=0.003",
            "--quiet",
            "--no-preview",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.join("preview.png").exists(), "resume drew a preview");
    // A lance on a liquid phase is refused.
    let text = std::fs::read_to_string(&case).unwrap()
        + "\n[[lance]]\nphase = \"water\"\ntip_z = 0.15\nspeed = 7.0\n";
    std::fs::write(dir.join("lance.toml"), text).unwrap();
    let o = sphdem(&["check", "lance.toml"], &dir);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("lance.0.phase") && stderr(&o).contains("is a liquid"),
        "{}",
        stderr(&o)
    );
}

/// Every argument of every subcommand says what it is in `-h` (issue 17:
/// `run CASE`, `resume --threads`, `check --set`, `init --list`, ... were
/// bare).
#[test]
fn every_argument_of_every_subcommand_has_a_line_of_help() {
    let dir = tempdir("help");
    let subs = [
        "run", "resume", "check", "init", "bench", "validate", "render", "plot",
    ];
    for sub in subs {
        let o = sphdem(&[sub, "-h"], &dir);
        assert!(o.status.success(), "{sub} -h");
        let text = String::from_utf8_lossy(&o.stdout).into_owned();
        let mut rows = 0;
        for line in text.lines().filter(|l| {
            let t = l.trim_start();
            l.starts_with("  ") && (t.starts_with('-') || t.starts_with('<') || t.starts_with('['))
        }) {
            rows += 1;
            // The name, then two or more spaces, then its help.
            let help = line
                .trim()
                .split("  ")
                .skip(1)
                .any(|f| !f.trim().is_empty());
            assert!(help, "`sphdem {sub}`: no help for `{}`", line.trim());
        }
        assert!(rows >= 1, "{sub}: {text}");
    }
}

#[test]
fn bench_names_its_cases_when_given_an_unknown_one() {
    let dir = tempdir("bench-unknown");
    let o = sphdem(&["bench", "no-such-case", "--steps", "1"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("no-such-case") && e.contains("converter-1m") && e.contains("droplet"),
        "{e}"
    );
    // A case restarted from CSV rows cannot be rescaled.
    let csv = dir.join("bath.csv");
    std::fs::write(&csv, "x,y,z\n0.1,0.01,0.05\n").unwrap();
    let text = sphdem::examples::find("dam-break").unwrap();
    let block = &text[text.find("[[block]]").unwrap()..];
    let end = block[1..].find("\n[").map_or(block.len(), |k| k + 1);
    let case = text.replacen(
        &block[..end],
        "[[initial]]\nphase = \"water\"\nfile = \"bath.csv\"\n",
        1,
    );
    std::fs::write(dir.join("restart.toml"), case).unwrap();
    let o = sphdem(
        &[
            "bench",
            "restart.toml",
            "--particles",
            "1000",
            "--steps",
            "1",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot be rescaled"), "{}", stderr(&o));
}

/// `sphdem validate` on a cheap case: the report and its figure land in
/// --out, --strict passes when every check does, and an unknown case is
/// bad input. (The whole quick set runs as tests in tests/validate.rs.)
#[test]
fn validate_writes_the_report_and_a_figure_per_case() {
    let dir = tempdir("validate");
    let o = sphdem(
        &[
            "validate", "--quick", "--strict", "--case", "dem-pair", "--out", "report",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("checks passed, 0 failed"),
        "{}",
        stderr(&o)
    );
    let md = std::fs::read_to_string(dir.join("report/report.md")).unwrap();
    assert!(md.contains("| dem-pair | momentum drift"), "{md}");
    assert!(md.contains("(dem-pair.png)"));
    let png = std::fs::read(dir.join("report/dem-pair.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    let o = sphdem(&["validate", "--case", "no-such-case"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("dam-break"),
        "names the cases: {}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `validate --export` writes the case files the suite runs, and `run
/// --max-steps` on one ends where the suite's own loop does: the head-on
/// pair's rebound after 60 steps, to the bit.
#[test]
fn an_exported_validation_case_runs_as_the_suite_runs_it() {
    let dir = tempdir("export");
    let o = sphdem(
        &[
            "validate", "--quick", "--case", "dem-pair", "--export", "cases",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let case = dir.join("cases/dem-pair-thesis-damping-5.toml");
    assert!(case.exists(), "{}", String::from_utf8_lossy(&o.stdout));
    let o = sphdem(
        &[
            "run",
            case.to_str().unwrap(),
            "--out",
            "pair",
            "--max-steps",
            "60",
            "--quiet",
            "--no-preview",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let diagnostics = std::fs::read_to_string(dir.join("pair/diagnostics.csv")).unwrap();
    let last = diagnostics.lines().last().unwrap();
    assert!(last.starts_with("60,"), "stops after 60 steps: {last}");
    let vz = |phase: &str| {
        let rows = sphdem::io::read_particle_csv(&dir.join(format!("pair/csv/{phase}_000060.csv")))
            .unwrap();
        rows[0].vel[2]
    };
    let pair = sphdem::validate::cases::head_on_pair("thesis", 5.0).unwrap();
    assert_eq!(vz("oxygen") - vz("steel"), pair.rebound_speed);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_read_only_output_folder_is_refused_and_left_intact() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempdir("readonly");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let run = [
        "run",
        "dam-break.toml",
        "--quiet",
        "--force",
        "--set",
        "simulation.end_time=0.0003",
        "--set",
        "simulation.output_interval=0.0001",
    ];
    assert!(sphdem(&run, &dir).status.success());
    let out = dir.join("runs/dam-break");
    let listing = |d: &Path| -> Vec<(PathBuf, Vec<u8>)> {
        let mut v = Vec::new();
        for sub in ["", "csv", "vtu"] {
            for e in std::fs::read_dir(d.join(sub)).unwrap() {
                let p = e.unwrap().path();
                if p.is_file() {
                    v.push((p.clone(), std::fs::read(&p).unwrap()));
                }
            }
        }
        v.sort();
        v
    };
    let before = listing(&out);
    // Permissions do not bind root: there, the run goes as `nobody`, owning
    // the folders (its own csv/ and vtu/ stay writable, as a user's would).
    let root = unsafe { libc::geteuid() } == 0;
    let mut prefix: Vec<String> = Vec::new();
    if root {
        let have = |c: &str| Command::new(c).arg("--version").output().is_ok();
        if !have("setpriv") {
            eprintln!("skipped: running as root without setpriv, permissions are not enforced");
            return;
        }
        let o = Command::new("chown")
            .args(["-R", "65534:65534"])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(o.status.success());
        prefix = [
            "setpriv",
            "--reuid=65534",
            "--regid=65534",
            "--clear-groups",
        ]
        .map(String::from)
        .to_vec();
    }
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o555)).unwrap();
    let as_user = |args: &[&str]| -> Output {
        let bin = env!("CARGO_BIN_EXE_sphdem");
        let mut cmd = match prefix.split_first() {
            Some((p, rest)) => {
                let mut c = Command::new(p);
                c.args(rest).arg(bin);
                c
            }
            None => Command::new(bin),
        };
        cmd.args(args).current_dir(&dir).output().unwrap()
    };
    let o = as_user(&run);
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o755)).ok();
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{msg}");
    assert!(
        msg.contains("runs/dam-break") && msg.contains("cannot write"),
        "{msg}"
    );
    assert_eq!(listing(&out), before, "the earlier snapshots are intact");
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o555)).unwrap();
    let o = as_user(&["resume", "runs/dam-break"]);
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o755)).ok();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
    assert_eq!(listing(&out), before);
}

/// A tuyere blows into the bath from below; one above the still bath blows
/// into the head space, and one whose gas meets the bath by the DEM
/// contact stalls by its exit: `check` says so by name, and is quiet for a
/// tuyere under the bath whose gas is dispersed in it.
#[test]
fn check_warns_of_a_tuyere_above_the_bath_or_caged_by_the_contact() {
    let dir = tempdir("tuyerecheck");
    assert!(
        sphdem(&["init", "converter-water", "."], &dir)
            .status
            .success()
    );
    let path = dir.join("converter-water.toml");
    let text = std::fs::read_to_string(&path).unwrap()
        + "\n[[tuyere]]\nphase = \"gas\"\nposition = [0.0, 0.0, 0.08]\ndiameter = 0.01\nspeed = 5.0\nmass_rate = 1.0e-4\n";
    std::fs::write(&path, text).unwrap();
    let o = sphdem(&["check", "converter-water.toml"], &dir);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        out.contains("warning: tuyere.0: its gas meets `water` by the DEM contact"),
        "{out}"
    );
    let dispersed = dir.join("dispersed.toml");
    let text = std::fs::read_to_string(&path).unwrap()
        + "\n[[interaction]]\nphases = [\"water\", \"gas\"]\nmodel = \"dispersed\"\n";
    std::fs::write(&dispersed, text).unwrap();
    let o = sphdem(&["check", "dispersed.toml"], &dir);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.contains("warning: tuyere"), "{out}");
    let o = sphdem(
        &[
            "check",
            "converter-water.toml",
            "--set",
            "tuyere.0.position=[0.0, 0.0, 0.9]",
        ],
        &dir,
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        out.contains("warning: tuyere.0: its exit at z = 0.9000 m lies above the still bath"),
        "{out}"
    );
}

/// A reader that stops early (`sphdem init --list | head -1`) ends sphdem
/// quietly, by SIGPIPE as any Unix tool, not with a panic on the broken
/// pipe (exit 101).
#[test]
fn a_closed_output_pipe_is_no_panic() {
    let dir = tempdir("pipe");
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sphdem"))
        .args(["init", "--list"])
        .current_dir(&dir)
        .stdout(writer)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(o.status.code(), Some(101), "{err}");
}

/// `check` advises on `simulation.hydrostatic_split`: off in a bath
/// stirred from below alone, on under a lance, on where it does nothing;
/// the `ladle-water` example as it stands gets none (since stop 36 the
/// split is stable between side walls, so that warning went).
#[test]
fn check_advises_on_the_hydrostatic_split() {
    let dir = tempdir("splitcheck");
    let example = |name: &str| format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let ladle = example("ladle-water");
    let warns = |args: &[&str]| {
        let o = sphdem(args, &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        out.lines()
            .filter(|l| l.contains("warning:") && l.contains("hydrostatic_split"))
            .count()
    };
    // A bath stirred from below with the split: nothing to warn of.
    assert_eq!(warns(&["check", &ladle]), 0);
    let off = [
        "check",
        &ladle,
        "--set",
        "simulation.hydrostatic_split=false",
    ];
    assert_eq!(warns(&off), 1);
    let combined = example("converter-water-combined");
    let lance = [
        "check",
        &combined,
        "--set",
        "simulation.hydrostatic_split=true",
    ];
    assert_eq!(warns(&lance), 1);
    let thesis = ["check", &ladle, "--set", "simulation.scheme=\"thesis\""];
    assert_eq!(warns(&thesis), 1);
}

/// `check` warns of a lance two of whose nozzles seed at one point (two
/// vertical 0.1 m discs 0.07 m apart: two gas spacings, so their lattices
/// share points), not of the thesis' star, whose touching discs seed 4 mm
/// apart at the closest, nor of the same pair a little further apart.
#[test]
fn check_warns_of_nozzles_that_seed_at_one_point() {
    let dir = tempdir("overlap");
    let steel = format!(
        "{}/examples/converter-steel.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let warned = |sets: &[&str]| {
        let mut args = vec!["check", steel.as_str()];
        for s in sets {
            args.extend(["--set", s]);
        }
        let o = sphdem(&args, &dir);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).to_string();
        out.lines()
            .filter(|l| l.contains("warning: lance.0: two nozzles put seeds"))
            .count()
    };
    assert_eq!(warned(&[]), 0, "the thesis' star");
    let pair = ["lance.0.nozzles=2", "lance.0.nozzle_circle_radius=0.035"];
    assert_eq!(warned(&pair), 1);
    let apart = ["lance.0.nozzles=2", "lance.0.nozzle_circle_radius=0.04"];
    assert_eq!(warned(&apart), 0);
}

/// `check --ranks` plans the slabs over each axis: one rank holds every
/// particle and needs no halo; a count of 0 is refused, naming the flag.
#[test]
fn check_plans_the_decomposition_over_ranks() {
    let dir = tempdir("ranks");
    let dam = format!("{}/examples/dam-break.toml", env!("CARGO_MANIFEST_DIR"));
    let o = sphdem(&["check", &dam, "--ranks", "1,3"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let total: u64 = out
        .lines()
        .filter_map(|l| l.trim().strip_prefix("phase "))
        .map(|l| l.split_whitespace().nth(1).unwrap().parse::<u64>().unwrap())
        .sum();
    let one =
        format!("1 ranks: {total}-{total} particles a rank (imbalance 1.000), halo 0-0 a rank");
    assert_eq!(out.matches(&one).count(), 3, "{out}");
    assert_eq!(out.matches("     3 ranks: ").count(), 3, "{out}");
    let o = sphdem(&["check", &dam, "--ranks", "2,0"], &dir);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--ranks"), "{}", stderr(&o));
}

/// Started by an MPI launcher, a build without the `mpi` feature refuses
/// to run the case once per rank, and says how to build one that can.
#[cfg(not(feature = "mpi"))]
#[test]
fn a_run_under_mpirun_without_the_feature_says_how_to_build_it() {
    let dir = common::tempdir("mpi-without-feature");
    assert!(
        common::sphdem(&["init", "dam-break", "."], &dir)
            .status
            .success()
    );
    let o = Command::new(env!("CARGO_BIN_EXE_sphdem"))
        .args(["run", "dam-break.toml", "--quiet"])
        .env("OMPI_COMM_WORLD_SIZE", "2")
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = common::stderr(&o);
    assert!(err.contains("--features mpi"), "{err}");
    assert!(!dir.join("runs").exists(), "nothing written");
}

/// `dem.density_completion` and `simulation.clamp_density` act in the
/// thesis scheme's density sum only: `check` says so where they would do
/// nothing (wcsph), and not in the thesis scheme's converter.
#[test]
fn check_warns_of_thesis_density_options_that_do_nothing() {
    let dir = tempdir("completion");
    for example in ["converter-water", "converter-thesis"] {
        assert!(sphdem(&["init", example, "."], &dir).status.success());
        let file = format!("{example}.toml");
        let o = sphdem(
            &[
                "check",
                &file,
                "--set",
                "dem.density_completion=true",
                "--set",
                "simulation.clamp_density=true",
            ],
            &dir,
        );
        assert!(o.status.success());
        let out = String::from_utf8_lossy(&o.stdout);
        for key in ["dem.density_completion", "simulation.clamp_density"] {
            let warned = out.contains(&format!("warning: {key} does nothing here"));
            assert_eq!(
                warned,
                example == "converter-water",
                "{example}, {key}: {out}"
            );
        }
    }
}
