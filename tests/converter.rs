//! Converter runs end to end, at reduced size: restart from a saved CSV.
//! The jet cavity's sweep over lance height and jet momentum is case 7 of
//! the validation suite (sphdem::validate::cavity, tests/validate.rs).

mod common;
use sphdem::simulation::Simulation;
use sphdem::validate::cavity::jet_case;

/// A run started from the CSV snapshots of another reproduces its state
/// exactly, then follows it closely (the saved state lacks only the
/// accelerations of the last evaluation).
#[test]
fn a_run_started_from_a_saved_csv_matches_the_state_it_was_saved_from() {
    let dir = std::env::temp_dir().join(format!("sphdem-restart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = jet_case(0.12, 15.0, 1.0).replace("[[lance]]", "[[lance_off]]");
    let text = text[..text.find("[[lance_off]]").unwrap()].to_string();
    let mut a = Simulation::new(common::case(&text));
    for _ in 0..50 {
        a.step().unwrap();
    }
    let path = dir.join("water.csv");
    sphdem::io::write_phase_csv(&path, &a.state.fluid[0], &sphdem::io::Field::ALL).unwrap();
    let restart = text.replace(
        "[[fill]]\nphase = \"water\"\nheight = 0.12",
        "[[initial]]\nphase = \"water\"\nfile = \"water.csv\"",
    );
    let case = sphdem::case::parse(dir.join("case.toml").to_str().unwrap(), &restart, &[]).unwrap();
    let mut b = Simulation::new(case);
    let (fa, fb) = (&a.state.fluid[0], &b.state.fluid[0]);
    assert_eq!(fa.len(), fb.len());
    // Same cells, same stable sort: the same order, bit for bit.
    assert_eq!(fa.pos, fb.pos);
    assert_eq!(fa.vel, fb.vel);
    assert_eq!(fa.density, fb.density);
    for _ in 0..20 {
        a.step().unwrap();
        b.step().unwrap();
    }
    let worst = (0..a.state.fluid[0].len())
        .map(|i| {
            let (p, q) = (a.state.fluid[0].pos.get(i), b.state.fluid[0].pos.get(i));
            (0..3).map(|k| (p[k] - q[k]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    println!("restart: largest position difference after 20 steps {worst:.3e} m");
    assert!(worst < 1e-3 * 0.015, "the restart follows the original");
    std::fs::remove_dir_all(&dir).ok();
}
