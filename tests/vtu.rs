//! VTU snapshots and their .pvd series: round trip bit for bit, the
//! collection's times and files, the `[output]` keys.

mod common;

use common::vtu::{read_pvd, read_vtu};
use sphdem::case::{self, Override};
use sphdem::io::{Field, Format};
use sphdem::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use std::path::{Path, PathBuf};
use std::process::Command;

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-vtu-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Values that a lossy or misaligned writer would change: signed zero,
/// subnormals, extremes, NaN with a payload.
fn awkward(k: usize) -> f64 {
    const V: [f64; 8] = [
        0.1,
        -0.0,
        5e-324,
        f64::MAX,
        -1.0 / 3.0,
        1e-300,
        f64::MIN_POSITIVE,
        12345.678,
    ];
    if k % 11 == 10 {
        f64::from_bits(0x7ff8_0000_dead_beef)
    } else {
        V[k % 8] * (1.0 + k as f64)
    }
}

fn phase(n: usize) -> PhaseParticles {
    let v3 = |o: usize| {
        let mut v = Vec3s::zeros(n);
        for i in 0..n {
            v.set(i, [0, 1, 2].map(|c| awkward(o + 3 * i + c)));
        }
        v
    };
    PhaseParticles {
        pos: v3(0),
        vel: v3(1),
        acc: (0..n)
            .map(|i| [0, 1, 2].map(|c| awkward(7 + 3 * i + c)))
            .collect(),
        density: (0..n).map(|i| awkward(3 + i)).collect(),
        pressure: (0..n).map(|i| awkward(5 + 2 * i)).collect(),
        surface: (0..n).map(|i| (i % 3 == 0) as u8).collect(),
        ..Default::default()
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn interleaved(v: &Vec3s) -> Vec<f64> {
    (0..v.len()).flat_map(|i| v.get(i)).collect()
}

#[test]
fn a_phase_reads_back_bit_for_bit() {
    let dir = tempdir("roundtrip");
    let p = phase(37);
    let path = dir.join("water_000000.vtu");
    sphdem::io::write_phase_vtu(&path, &p, &Field::ALL).unwrap();
    let vtu = read_vtu(&path);
    assert_eq!(vtu.n_points, 37);
    assert_eq!(
        vtu.names("PointData"),
        ["velocity", "acceleration", "density", "pressure", "surface"]
    );
    assert_eq!(bits(&vtu.get("Points").f64s()), bits(&interleaved(&p.pos)));
    assert_eq!(vtu.get("velocity").components, 3);
    assert_eq!(
        bits(&vtu.get("velocity").f64s()),
        bits(&interleaved(&p.vel))
    );
    let acc: Vec<f64> = p.acc.iter().flatten().copied().collect();
    assert_eq!(bits(&vtu.get("acceleration").f64s()), bits(&acc));
    assert_eq!(bits(&vtu.get("density").f64s()), bits(&p.density));
    assert_eq!(bits(&vtu.get("pressure").f64s()), bits(&p.pressure));
    assert_eq!(vtu.get("surface").u8s(), p.surface);
    assert!(!dir.join("water_000000.vtu.tmp").exists());

    // A subset of fields, in the canonical order whatever the order asked.
    sphdem::io::write_phase_vtu(&path, &p, &[Field::Pressure, Field::Velocity]).unwrap();
    let vtu = read_vtu(&path);
    assert_eq!(vtu.names("PointData"), ["velocity", "pressure"]);
    assert_eq!(bits(&vtu.get("pressure").f64s()), bits(&p.pressure));

    // No particles and no fields is still a valid file.
    sphdem::io::write_phase_vtu(&path, &phase(0), &[]).unwrap();
    assert_eq!(read_vtu(&path).n_points, 0);

    let walls = BoundaryParticles {
        pos: phase(5).pos,
        vel: Vec3s::zeros(5),
    };
    let path = dir.join("boundary.vtu");
    sphdem::io::write_boundary_vtu(&path, &walls).unwrap();
    let vtu = read_vtu(&path);
    assert!(vtu.names("PointData").is_empty());
    assert_eq!(
        bits(&vtu.get("Points").f64s()),
        bits(&interleaved(&walls.pos))
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_pvd_lists_every_time_and_file_exactly() {
    let dir = tempdir("pvd");
    let path = dir.join("water.pvd");
    let sets: Vec<(f64, String)> = [0.0, 0.1 + 0.2, 1.0 / 3.0, 1e-7, 2.5]
        .iter()
        .enumerate()
        .map(|(k, &t)| (t, format!("water_{k:06}.vtu")))
        .collect();
    for n in [1, sets.len()] {
        sphdem::io::write_pvd(&path, &sets[..n]).unwrap();
        let got = read_pvd(&path);
        assert_eq!(got.len(), n);
        for ((t, f), (want_t, want_f)) in got.iter().zip(&sets) {
            assert_eq!(t.to_bits(), want_t.to_bits(), "the time round-trips");
            assert_eq!(f, want_f);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn sphdem(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sphdem"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn a_vtu_run_writes_a_pvd_series_of_the_selected_phases_and_fields() {
    let dir = tempdir("run");
    assert!(sphdem(&["init", "dam-break", "."], &dir).status.success());
    let o = sphdem(
        &[
            "run",
            "dam-break.toml",
            "--quiet",
            "--set",
            "simulation.end_time=0.002",
            "--set",
            "simulation.output_interval=0.001",
            "--set",
            "output.format=[\"vtu\"]",
            "--set",
            "output.phases=[\"water\"]",
            "--set",
            "output.fields=[\"density\", \"velocity\"]",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("runs/dam-break");
    assert!(!out.join("csv").exists() && !out.join("vtk").exists());
    assert!(
        !out.join("vtu/boundary.vtu").exists(),
        "not a selected phase"
    );
    // The diagnostics' rows are the snapshots: their times and counts.
    let diag = std::fs::read_to_string(out.join("diagnostics.csv")).unwrap();
    let rows: Vec<(u64, f64, usize)> = diag
        .lines()
        .skip(1)
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (
                c[0].parse().unwrap(),
                c[1].parse().unwrap(),
                c[3].parse().unwrap(),
            )
        })
        .collect();
    assert_eq!(rows.len(), 3);
    let series = read_pvd(&out.join("vtu/water.pvd"));
    assert_eq!(series.len(), rows.len());
    for ((t, file), (step, time, n)) in series.iter().zip(&rows) {
        assert_eq!(t, time);
        assert_eq!(file, &format!("water_{step:06}.vtu"));
        let vtu = read_vtu(&out.join("vtu").join(file));
        assert_eq!(vtu.n_points, *n);
        assert_eq!(vtu.names("PointData"), ["velocity", "density"]);
    }
    let mut files: Vec<String> = std::fs::read_dir(out.join("vtu"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    files.sort();
    assert_eq!(
        files,
        ["water.pvd", "water_000000.vtu", &series[1].1, &series[2].1]
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// dam-break with its `[output]` table replaced.
fn dam_break(output: &str) -> String {
    let text = sphdem::examples::find("dam-break").unwrap();
    let at = text.find("[output]").unwrap();
    assert!(!text[at..].contains("\n["), "[output] is the last table");
    format!("{}[output]\n{output}\n", &text[..at])
}

fn parse(text: &str, sets: &[&str]) -> Result<case::Case, case::ConfigError> {
    let sets: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    case::parse("case.toml", text, &sets)
}

#[test]
fn output_keys_select_formats_phases_and_fields() {
    let c = parse(&dam_break(""), &[]).unwrap();
    assert_eq!(c.output.format, [Format::Vtu, Format::Csv], "the default");
    assert_eq!(c.output.fields, Field::ALL);
    assert!(c.output.writes("water") && c.output.writes("boundary"));
    let c = parse(&dam_break("phases = [\"boundary\"]\nfields = []"), &[]).unwrap();
    assert!(!c.output.writes("water") && c.output.writes("boundary"));
    assert!(c.output.fields.is_empty());
    // The switches of older cases still work, on top of `format`.
    for (output, sets, want) in [
        (
            "csv = true\nvtk = true",
            vec![],
            vec![Format::Vtu, Format::Csv, Format::Vtk],
        ),
        ("csv = false", vec![], vec![Format::Vtu]),
        (
            "format = [\"vtk\", \"csv\", \"vtk\"]",
            vec!["output.vtk=false"],
            vec![Format::Csv],
        ),
        (
            "",
            vec!["output.format=[]", "output.csv=true"],
            vec![Format::Csv],
        ),
    ] {
        let c = parse(&dam_break(output), &sets).unwrap();
        assert_eq!(c.output.format, want, "{output} {sets:?}");
        // The resolved settings name only `format`, and read back the same.
        let text = toml::to_string(&c).unwrap();
        assert!(!text.contains("vtk =") && !text.contains("csv ="), "{text}");
        let again = parse(&text, &[]).unwrap();
        assert_eq!(again.output.format, want);
    }
}

#[test]
fn unknown_formats_phases_and_fields_name_file_line_and_key() {
    for (output, key, words) in [
        (
            "format = [\"vtu\", \"vtp\"]",
            "output.format",
            ["`vtp`", "vtu"],
        ),
        (
            "phases = [\"water\", \"steel\"]",
            "output.phases",
            ["`steel`", "water, boundary"],
        ),
        (
            "fields = [\"density\", \"temperature\"]",
            "output.fields",
            ["`temperature`", "pressure"],
        ),
    ] {
        let text = dam_break(output);
        let e = parse(&text, &[]).unwrap_err();
        let line = text.lines().position(|l| l == output).unwrap() + 1;
        assert_eq!(
            (e.source.as_str(), e.line, e.key.as_str()),
            ("case.toml", Some(line), key),
            "{e}"
        );
        for w in words {
            assert!(e.to_string().contains(w), "`{w}` in {e}");
        }
        // The same through --set names the override.
        let value = output.split_once(" = ").unwrap().1;
        let set = format!("{key}={value}");
        let e = parse(&dam_break(""), &[&set]).unwrap_err();
        assert_eq!(e.source, format!("--set {set}"), "{e}");
        assert!(e.to_string().contains(words[0]), "{e}");
    }
}
