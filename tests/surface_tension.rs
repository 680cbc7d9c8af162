//! Surface tension at low viscosity (issue 16, item 1): the curvature CSF
//! holds a drop at rest and its Laplace pressure
//! (docs/validation.md, "Surface tension at low viscosity").

use sphdem::validate::cases::{DropAtRest, LatticeDrop, drop_at_rest};

/// The mean pressure inside over the samples from `from` capillary times
/// on, over 2 sigma / R.
fn laplace_ratio(d: &DropAtRest, from: f64) -> f64 {
    let late: Vec<f64> = (d.samples.iter())
        .filter(|s| s.0 >= from)
        .map(|s| s.2)
        .collect();
    late.iter().sum::<f64>() / late.len() as f64 / d.laplace
}

/// Nothing leaves the drop (beyond 1.5 R, or the domain) and its kinetic
/// energy over the last capillary time is below the first's.
fn assert_one_drop_that_settles(d: &DropAtRest, end: f64, what: &str) {
    assert_eq!(d.remaining, d.particles, "{what}: particles deleted");
    if let Some(s) = d.samples.iter().find(|s| s.3 > 0) {
        panic!("{what}: {} particles beyond 1.5 R at {:.2} t_c", s.3, s.0);
    }
    let largest = |from: f64, to: f64| {
        (d.samples.iter())
            .filter(|s| s.0 > from && s.0 <= to)
            .map(|s| s.1)
            .fold(0.0, f64::max)
    };
    let (first, last) = (largest(0.0, 1.0), largest(end - 1.0, end));
    assert!(
        last < first,
        "{what}: kinetic energy {last:.3e} J at the end against {first:.3e} J at first"
    );
}

/// `drop` released at rest stays one drop and settles over 20 t_c.
fn holds_for_twenty_capillary_times(drop: &LatticeDrop, what: &str) {
    let d = drop_at_rest(drop, 20.0).unwrap();
    assert_one_drop_that_settles(&d, 20.0, what);
}

/// [`assert_one_drop_that_settles`], and the pressure inside (r < R / 2,
/// mean from 2 t_c on) is 2 sigma / R within 5 %.
fn assert_at_rest(d: &DropAtRest, end: f64) {
    assert_one_drop_that_settles(d, end, "the drop");
    let ratio = laplace_ratio(d, 2.0);
    eprintln!("pressure inside / (2 sigma / R) = {ratio:.3} from 2 t_c");
    assert!(
        (ratio - 1.0).abs() < 0.05,
        "pressure inside / (2 sigma / R) = {ratio:.3}"
    );
}

/// The validation drop (R = 10 spacings, rho = 1000, sigma = 1 N/m, mu =
/// 0.1 Pa s: Ohnesorge number 0.014; c0 = 3 m/s, h = 3 dx) released at
/// rest as a lattice sphere, for 4 capillary times (at mu = 0.0707 Pa s
/// the same drop held 1.016 of Laplace and settled to 4e-9 J over 20 t_c,
/// stop 38).
#[test]
fn a_drop_at_rest_holds_its_laplace_pressure() {
    assert_at_rest(&drop_at_rest(&LatticeDrop::VALIDATION, 4.0).unwrap(), 4.0);
}

/// The same drop at h = 2.5 dx (the validation drop's until stop 38, below
/// the documented support) for 6 capillary times. `cargo test --release
/// -- --ignored` runs it (about 1 min).
#[test]
#[ignore = "outside the documented range (h < 3 dx: at rest drops hold at 2.5 dx since stop 39, but a large swing sheds there, stop 40), not in CI for time (1 min); passes since stop 39 (inside 1.010 of Laplace, settles). At stop 38: at h = 2.5 dx the drop rang: the pressure inside is 0.94 of 2 sigma / R over 2-6 t_c (+-15 % from sample to sample) and the kinetic energy rises (2.8e-4 J at 5 t_c against 1.4e-4 J in the first t_c); nothing leaves; at cfl 0.1 the same. At h = 3 dx it settles (the test above)"]
fn a_drop_at_rest_at_two_and_a_half_spacings_support_settles() {
    let drop = LatticeDrop {
        support: 2.5,
        ..LatticeDrop::VALIDATION
    };
    assert_at_rest(&drop_at_rest(&drop, 6.0).unwrap(), 6.0);
}

/// A uniform number in [0, 1) from `seed` and `k` (splitmix64): the
/// property test's draws, the same on every machine.
fn draw(seed: u64, k: u64) -> f64 {
    let mut x = seed.wrapping_add(k.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((x ^ (x >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Drops at rest drawn at random inside the range where the curvature CSF
/// is documented to hold (`sphdem::physics::surface::HOLDS_*`: h = 3 dx,
/// mu / sqrt(rho sigma dx) >= 0.014, rho c0^2 dx / sigma >= 30), each
/// run for 20 capillary times: 8-10 spacings per radius, sigma 0.05-2
/// N/m, the particle Ohnesorge number 1-2 times its bound and the
/// capillary stiffness 1-2 times its (so c0 and mu follow from sigma).
/// Each stays one drop (nothing beyond 1.5 R, nothing deleted) and its
/// kinetic energy over the last capillary time is below the first's.
#[test]
#[ignore = "slow (3.1 min on 2 threads); passes: the three draws of the range redrawn at stop 40 (R 8, 9, 10 dx; Oh_dx 0.028, 0.020, 0.022; stiffness 50, 44, 49) hold and settle, inside 1.032, 1.029 and 1.014 of Laplace; the stop-39 range (Oh_dx >= 0.028, stiffness >= 45, seed 38) passed at 1.014, 1.031 and 1.021; at stop 38 its third, R = 9 dx, rang up in mode 2 (the CSF pumped it)"]
fn any_drop_inside_the_documented_range_stays_one_drop_and_settles() {
    use sphdem::physics::surface::{HOLDS_PARTICLE_OHNESORGE, HOLDS_STIFFNESS, HOLDS_SUPPORT};
    let seed = 40;
    for k in 0..3 {
        let u = |i: u64| draw(seed, 4 * k + i);
        let (rho, dx) = (1000.0, 0.005);
        let sigma = 0.05 + 1.95 * u(0);
        let drop = LatticeDrop {
            spacings: (8.0 + 3.0 * u(1)).floor(),
            spacing: dx,
            rest_density: rho,
            surface_tension: sigma,
            viscosity: HOLDS_PARTICLE_OHNESORGE * (1.0 + u(2)) * (rho * sigma * dx).sqrt(),
            sound_speed: (HOLDS_STIFFNESS * (1.0 + u(3)) * sigma / (rho * dx)).sqrt(),
            support: HOLDS_SUPPORT,
            elongation: 0.0,
        };
        let d = drop_at_rest(&drop, 20.0).unwrap();
        eprintln!(
            "{drop:?}: pressure inside {:.3} of 2 sigma / R from 2 t_c",
            laplace_ratio(&d, 2.0)
        );
        assert_one_drop_that_settles(&d, 20.0, &format!("{drop:?}"));
    }
}

/// The target: a drop at the Ohnesorge number 0.01 at its fewest
/// spacings per radius, 8 (mu = 0.0632 Pa s: mu / sqrt(rho sigma dx) =
/// 0.028), holds for 20 capillary times at the validation drop's h = 3 dx
/// and c0 = 3 m/s.
#[test]
fn a_drop_at_an_ohnesorge_number_of_one_hundredth_holds_for_twenty_capillary_times() {
    let drop = LatticeDrop {
        spacings: 8.0,
        viscosity: 0.01 * (1000.0f64 * 1.0 * 0.04).sqrt(),
        ..LatticeDrop::VALIDATION
    };
    holds_for_twenty_capillary_times(&drop, "Oh 0.01");
}

/// The same drop at R = 10 spacings (mu = 0.0707 Pa s, Oh_dx 0.032) with
/// the kernel's support at 2.6 spacings, below the documented 3.
#[test]
#[ignore = "outside the documented range (h < 3 dx: at rest drops hold at 2.5 dx since stop 39, but a large swing sheds there, stop 40), slow (about 4 min); passes since stop 39. At stop 38: at h = 2.6 dx and c0 = 6 m/s it shed from 2 t_c, 78 particles beyond 1.5 R at 3 t_c; at h = 3 dx it settles to 3e-9 J by 20 t_c"]
fn a_drop_at_two_point_six_spacings_support_holds_at_an_ohnesorge_number_of_one_hundredth() {
    let drop = LatticeDrop {
        viscosity: 0.0707,
        sound_speed: 6.0,
        support: 2.6,
        ..LatticeDrop::VALIDATION
    };
    holds_for_twenty_capillary_times(&drop, "h = 2.6 dx, Oh 0.01");
}

/// The validation drop (mu = 0.1 Pa s) at h = 2.5 dx and c0 = 6 m/s for 20
/// capillary times.
#[test]
#[ignore = "outside the documented range (h < 3 dx: at rest drops hold at 2.5 dx since stop 39, but a large swing sheds there, stop 40), slow (about 6 min); passes since stop 39. At stop 38: from 9 t_c the drop elongated along a lattice axis (sqrt(5 <x^2>) / R 1.00 -> 1.06 by 11.5 t_c), 8 particles beyond 1.5 R at 9.5 t_c, atomised by 14 t_c; at c0 = 10 m/s the same by 10-12 t_c; at h = 2.6 dx it holds 20 t_c"]
fn the_validation_drop_at_two_and_a_half_spacings_support_holds_for_twenty_capillary_times() {
    let drop = LatticeDrop {
        sound_speed: 6.0,
        support: 2.5,
        ..LatticeDrop::VALIDATION
    };
    holds_for_twenty_capillary_times(&drop, "h = 2.5 dx");
}
