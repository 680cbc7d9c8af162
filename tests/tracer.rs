//! The passive tracer and its probes (issue 15, item 4): the tracer rides
//! with its particles, is conserved, is written in the snapshots and
//! `diagnostics.csv`, and bad tracer input is refused with its key.

mod common;
use common::{sphdem, stderr, tempdir};
use sphdem::simulation::Simulation;
use std::f64::consts::TAU;

const LENGTH: f64 = 0.08;
const SPEED: f64 = 0.4;

/// A liquid filling a periodic box, moving as a whole at `SPEED` along x in
/// zero gravity, its first quarter in x carrying the tracer.
fn moving_box() -> String {
    format!(
        r#"
[simulation]
scheme = "wcsph"
end_time = 0.05
output_interval = 0.05
dt = 2.0e-4
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.01
[domain]
min = [0.0, 0.0, 0.0]
max = [{LENGTH}, 0.04, 0.04]
periodic = ["x", "y", "z"]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = 0.004
sound_speed = 10.0
viscosity = 1.0e-3
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [{LENGTH}, 0.04, 0.04]
velocity = [{SPEED}, 0.0, 0.0]
[boundary]
shape = "none"
[[tracer]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.02, 0.04, 0.04]
value = 2.5
"#
    )
}

/// Where along the periodic x the tracer sits: the angle of its weighted
/// circular mean, as a distance.
fn tracer_x(sim: &Simulation) -> f64 {
    let f = &sim.state.fluid[0];
    let t = f.tracer.as_ref().unwrap();
    let (mut s, mut c) = (0.0, 0.0);
    for (i, &v) in t.iter().enumerate() {
        let a = TAU * f.pos.x[i] / LENGTH;
        s += v * a.sin();
        c += v * a.cos();
    }
    s.atan2(c).rem_euclid(TAU) * LENGTH / TAU
}

/// The particles carry the tracer through every cell sort and periodic
/// wrap: the tracer moves with the flow (its centre by U t), no value is
/// made or lost, and the bath-wide measures see it.
#[test]
fn a_tracer_rides_with_the_liquid_that_carries_it() {
    let mut sim = Simulation::try_new(common::case(&moving_box())).unwrap();
    let f0 = &sim.state.fluid[0];
    let start: Vec<f64> = f0.tracer.clone().unwrap();
    let marked = start.iter().filter(|&&v| v == 2.5).count();
    assert_eq!(marked * 4, f0.len(), "a quarter of the lattice is marked");
    let x0 = tracer_x(&sim);
    for _ in 0..300 {
        sim.step().unwrap();
    }
    let f = &sim.state.fluid[0];
    let mut now = f.tracer.clone().unwrap();
    let mut before = start.clone();
    now.sort_by(f64::total_cmp);
    before.sort_by(f64::total_cmp);
    assert_eq!(
        now, before,
        "the same values on the same number of particles"
    );
    let moved = (tracer_x(&sim) - x0).rem_euclid(LENGTH);
    let expected = SPEED * sim.state.time;
    assert!(
        (moved - expected).abs() < 1e-6,
        "the tracer moved {moved} m, the liquid {expected} m"
    );
    // The particles have been re-sorted and wrapped: more than a cell and
    // across the box's end (0.02 m of marked slab from x = 0.02 m).
    assert!(expected > 0.02, "{expected}");
    let (mean, spread) = sphdem::mixing::spread(f).unwrap();
    assert!((mean - 2.5 / 4.0).abs() < 1e-12, "{mean}");
    assert!((spread - 3f64.sqrt()).abs() < 1e-12, "{spread}");
}

/// A pulse that enters at `time`: until then the phase carries none; in
/// the step that reaches it the particles then inside the box take the
/// value, and the mixing time counts from it.
#[test]
fn a_later_pulse_enters_when_the_clock_reaches_it() {
    let case = moving_box().replace("value = 2.5\n", "value = 2.5\ntime = 0.02\n");
    assert!(case.contains("time = 0.02"));
    let mut sim = Simulation::try_new(common::case(&case)).unwrap();
    let total = |sim: &Simulation| {
        sim.state.fluid[0]
            .tracer
            .as_ref()
            .unwrap()
            .iter()
            .sum::<f64>()
    };
    while total(&sim) == 0.0 {
        assert!(sim.state.time < 0.02, "nothing before the pulse");
        sim.step().unwrap();
    }
    assert!(sim.state.time >= 0.02 && sim.state.time - sim.state.dt < 0.02);
    let f = &sim.state.fluid[0];
    let t = f.tracer.as_ref().unwrap();
    let inside = |i: usize| f.pos.x[i] <= 0.02;
    assert!((0..f.len()).all(|i| t[i] == if inside(i) { 2.5 } else { 0.0 }));
    assert_eq!(t.iter().filter(|&&c| c == 2.5).count() * 4, f.len());
}

/// A periodic box of liquid in the shear wave u_x = U sin(k z), its tracer
/// varying across the shear as 1 + A sin(k y): the tracer's eddy
/// diffusivity is (C_s dx)^2 |du/dz| / Sc_t = (C_s dx)^2 U k |cos(k z)| /
/// Sc_t, and in the first step each particle's tracer changes at
/// d c / dt = -D(z) k^2 A sin(k y) (DualSPHysics' C_s = 0.12, Sc_t = 0.7;
/// `physics::tracer`), the sum of the tracer kept.
#[test]
fn a_shear_mixes_the_tracer_at_its_eddy_diffusivity() {
    const SIDE: f64 = 0.16;
    const DX: f64 = 0.004;
    const U: f64 = 1.0;
    const A: f64 = 0.5;
    let case = format!(
        r#"
[simulation]
scheme = "wcsph"
end_time = 0.01
output_interval = 0.01
dt = 1.0e-4
gravity = [0.0, 0.0, 0.0]
artificial_viscosity = 0.0
[kernel]
h = {h}
[domain]
min = [0.0, 0.0, 0.0]
max = [0.04, {SIDE}, {SIDE}]
periodic = ["x", "y", "z"]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = {DX}
sound_speed = 20.0
viscosity = 1.0e-3
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.04, {SIDE}, {SIDE}]
[boundary]
shape = "none"
[[tracer]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.04, {SIDE}, {SIDE}]
"#,
        h = 2.5 * DX
    );
    let mut sim = Simulation::try_new(common::case(&case)).unwrap();
    let k = TAU / SIDE;
    let profile = |y: f64| 1.0 + A * (k * y).sin();
    {
        let f = &mut sim.state.fluid[0];
        for i in 0..f.len() {
            let p = f.pos.get(i);
            f.vel.set(i, [U * (k * p[2]).sin(), 0.0, 0.0]);
        }
        let values = (0..f.len()).map(|i| profile(f.pos.y[i])).collect();
        f.tracer = Some(values);
    }
    let sum0: f64 = sim.state.fluid[0].tracer.as_ref().unwrap().iter().sum();
    sim.step().unwrap();
    let dt = sim.state.time;
    let f = &sim.state.fluid[0];
    let t = f.tracer.as_ref().unwrap();
    let scale = (0.12 * DX).powi(2) / 0.7;
    let (mut num, mut den) = (0.0, 0.0);
    for (i, &c) in t.iter().enumerate() {
        let (y, z) = (f.pos.y[i], f.pos.z[i]);
        let measured = (c - profile(y)) / dt;
        let expected = -scale * U * k * (k * z).cos().abs() * k * k * A * (k * y).sin();
        num += measured * expected;
        den += expected * expected;
    }
    let ratio = num / den;
    println!("eddy diffusion rate / (C_s dx)^2 |S| k^2 A / Sc_t: {ratio:.4}");
    assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
    let sum: f64 = t.iter().sum();
    assert!(((sum - sum0) / sum0).abs() < 1e-13, "{sum} against {sum0}");
}

/// The dam break with a tracer in its column's top half and two probes:
/// the snapshots carry the tracer, `diagnostics.csv` its mean, spread and
/// probe readings, the probes read the tracer where they stand, the mean
/// holds (no particle is lost), and the run reports that 0.02 s does not
/// mix the tank.
#[test]
fn the_probes_record_the_tracer_and_the_run_reports_the_mixing() {
    let dir = tempdir("tracer-dam");
    let case = sphdem::examples::find("dam-break")
        .unwrap()
        .replace("end_time = 0.2 ", "end_time = 0.02")
        + r#"
[[tracer]]
phase = "water"
min = [0.0, 0.0, 0.06]
max = [0.05715, 0.02286, 0.1143]
[mixing]
phase = "water"
probes = [[0.03, 0.0114, 0.09], [0.03, 0.0114, 0.02]]
"#;
    assert!(case.contains("end_time = 0.02"));
    std::fs::write(dir.join("case.toml"), &case).unwrap();
    let o = sphdem(&["run", "case.toml", "--out", "out", "--no-preview"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    let diag = std::fs::read_to_string(dir.join("out/diagnostics.csv")).unwrap();
    let mut lines = diag.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert_eq!(
        first[col("probe_0")],
        1.0,
        "the top probe starts in the tracer"
    );
    assert_eq!(first[col("probe_1")], 0.0, "the bottom one outside");
    let mean = col("tracer_mean_water");
    assert!(first[mean] > 0.4 && first[mean] < 0.6, "{}", first[mean]);
    assert!(((last[mean] - first[mean]) / first[mean]).abs() < 1e-12);
    assert!(
        last[col("tracer_spread_water")] > 0.5,
        "not mixed in 0.02 s"
    );
    let snapshot = std::fs::read_to_string(dir.join("out/csv/water_000000.csv")).unwrap();
    assert!(snapshot.lines().next().unwrap().ends_with(",tracer"));
    let vtu = std::fs::read(dir.join("out/vtu/water_000000.vtu")).unwrap();
    assert!(String::from_utf8_lossy(&vtu).contains("Name=\"tracer\""));
    assert!(
        stderr(&o).contains("`water` not mixed within +-5 % by t = 0.020 s"),
        "{}",
        stderr(&o)
    );
    let o = sphdem(&["plot", "out"], &dir);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("out/plot_mixing.png").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

/// A tracer box that holds no particle of its phase, probes of a phase
/// without a tracer, or a probe outside the bath: refused by `check`,
/// naming the key.
#[test]
fn bad_tracer_input_is_refused_with_its_key() {
    let dir = tempdir("tracer-bad");
    let base = sphdem::examples::find("dam-break").unwrap().to_string();
    let cases = [
        (
            "[[tracer]]\nphase = \"water\"\nmin = [0.3, 0.0, 0.1]\nmax = [0.35, 0.02, 0.15]\n",
            "tracer.0: the box",
        ),
        (
            "[mixing]\nphase = \"water\"\nprobes = [[0.03, 0.01, 0.05]]\n",
            "mixing.phase",
        ),
        (
            "[[tracer]]\nphase = \"water\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.05, 0.02, 0.05]\n[mixing]\nphase = \"water\"\nprobes = [[0.3, 0.01, 0.15]]\n",
            "mixing.probes: probe 0",
        ),
        (
            "[[tracer]]\nphase = \"steel\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.05, 0.02, 0.05]\n",
            "tracer.0.phase",
        ),
        (
            "[[tracer]]\nphase = \"water\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.05, 0.02, 0.05]\ntime = 5.0\n",
            "key `tracer.0.time`: the pulse must enter between 0 and simulation.end_time",
        ),
    ];
    for (k, (extra, expected)) in cases.iter().enumerate() {
        let name = format!("bad{k}.toml");
        std::fs::write(dir.join(&name), format!("{base}\n{extra}")).unwrap();
        let o = sphdem(&["check", &name], &dir);
        assert!(!o.status.success(), "{extra}");
        assert!(stderr(&o).contains(expected), "{expected}: {}", stderr(&o));
    }
    std::fs::remove_dir_all(&dir).ok();
}
