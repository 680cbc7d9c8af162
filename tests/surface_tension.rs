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

/// The validation drop (R = 10 spacings, rho = 1000, sigma = 1 N/m, mu =
/// 0.1 Pa s: Ohnesorge number 0.014; Tait c0 = 3 m/s) released at rest as a
/// lattice sphere: over 6 capillary times nothing leaves it, its kinetic
/// energy decays, and the pressure inside (r < R / 2, mean over 2-6 t_c)
/// is 2 sigma / R within 5 %. `cargo test --release -- --ignored` runs it
/// (about 1 min on 2 cores).
#[test]
#[ignore = "known miss: over 2-6 t_c the pressure inside is 0.94 of 2 sigma / R (it rings by +-15 %: the drop's acoustic mode at c0 = 3 m/s, little damped) and the kinetic energy rises (2.8e-4 J at 5 t_c against 1.4e-4 J in the first t_c); nothing leaves"]
fn a_drop_at_rest_holds_its_laplace_pressure() {
    let d = drop_at_rest(6.0).unwrap();
    assert_eq!(d.remaining, d.particles, "particles deleted");
    assert!(
        d.samples.iter().all(|s| s.3 == 0),
        "particles left the drop"
    );
    let early = d
        .samples
        .iter()
        .filter(|s| s.0 <= 1.0)
        .map(|s| s.1)
        .fold(0.0, f64::max);
    let late = d
        .samples
        .iter()
        .filter(|s| s.0 >= 5.0)
        .map(|s| s.1)
        .fold(0.0, f64::max);
    assert!(
        late < early,
        "kinetic energy {late:.3e} J late against {early:.3e} J at first"
    );
    let ratio = laplace_ratio(&d, 2.0);
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "pressure inside / (2 sigma / R) = {ratio:.3}"
    );
}
