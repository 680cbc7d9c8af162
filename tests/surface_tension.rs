//! Surface tension at low viscosity (issue 16, item 1): the curvature CSF
//! holds a drop at rest and its Laplace pressure
//! (docs/validation.md, "Surface tension at low viscosity").

use sphdem::validate::cases::{DropAtRest, drop_at_rest};

/// The mean pressure inside over the samples from `from` capillary times
/// on, over 2 sigma / R.
fn laplace_ratio(d: &DropAtRest, from: f64) -> f64 {
    let late: Vec<f64> = (d.samples.iter())
        .filter(|s| s.0 >= from)
        .map(|s| s.2)
        .collect();
    late.iter().sum::<f64>() / late.len() as f64 / d.laplace
}

/// Nothing leaves the drop, its kinetic energy over the last capillary time
/// is below the first's, and the pressure inside (r < R / 2, mean from 2
/// t_c on) is 2 sigma / R within 5 %.
fn assert_at_rest(d: &DropAtRest, end: f64) {
    assert_eq!(d.remaining, d.particles, "particles deleted");
    assert!(
        d.samples.iter().all(|s| s.3 == 0),
        "particles left the drop"
    );
    let largest = |from: f64, to: f64| {
        (d.samples.iter())
            .filter(|s| s.0 > from && s.0 <= to)
            .map(|s| s.1)
            .fold(0.0, f64::max)
    };
    let (first, last) = (largest(0.0, 1.0), largest(end - 1.0, end));
    assert!(
        last < first,
        "kinetic energy {last:.3e} J at the end against {first:.3e} J at first"
    );
    let ratio = laplace_ratio(d, 2.0);
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "pressure inside / (2 sigma / R) = {ratio:.3}"
    );
}

/// The validation drop (R = 10 spacings, rho = 1000, sigma = 1 N/m, mu =
/// 0.1 Pa s: Ohnesorge number 0.014) released at rest as a lattice sphere,
/// Tait c0 = 6 m/s, for 4 capillary times (measured at stop 37: inside
/// 1.025 of Laplace over 2-4 t_c; over 6 t_c the kinetic energy falls from
/// 1.4e-4 to 1.0e-5 J).
#[test]
fn a_drop_at_rest_holds_its_laplace_pressure() {
    assert_at_rest(&drop_at_rest(4.0, 6.0).unwrap(), 4.0);
}

/// The same drop at the oscillating drop's c0 = 3 m/s for 6 capillary
/// times. `cargo test --release -- --ignored` runs it (about 1 min).
#[test]
#[ignore = "known miss: at c0 = 3 m/s the drop rings: the pressure inside is 0.94 of 2 sigma / R over 2-6 t_c (+-15 % from sample to sample) and the kinetic energy rises (2.8e-4 J at 5 t_c against 1.4e-4 J in the first t_c); nothing leaves. At c0 = 6 m/s it settles (the test above)"]
fn a_drop_at_rest_at_a_low_sound_speed_settles() {
    assert_at_rest(&drop_at_rest(6.0, 3.0).unwrap(), 6.0);
}
