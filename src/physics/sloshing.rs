//! The free-surface sloshing modes of an open tank by linear potential
//! theory (Ibrahim 2005, Liquid Sloshing Dynamics, ch. 1-2): a mode of
//! wavenumber k in liquid H deep oscillates at omega^2 = g k tanh(k H), k
//! set by the tank's cross-section. A spectrum of the cavity depth marks
//! them so that the bath's sloshing can be told from the cavity's own
//! oscillation.

use crate::Real;
use std::f64::consts::PI;

/// A sloshing mode: its indices (m, n) and frequency (Hz).
pub type Mode = ((u32, u32), Real);

/// Frequency (Hz) of the mode of wavenumber `k` (1/m) in liquid `depth` deep.
pub fn frequency(k: Real, depth: Real, g: Real) -> Real {
    (g * k * (k * depth).tanh()).sqrt() / (2.0 * PI)
}

/// The modes (m, n) of a rectangular tank `lx` x `ly`, with
/// k = pi sqrt((m / lx)^2 + (n / ly)^2), that a jet on the tank's centre
/// excites (m and n even), up to `f_max`, lowest first, one of each
/// frequency.
pub fn rectangular(lx: Real, ly: Real, depth: Real, g: Real, f_max: Real) -> Vec<Mode> {
    let mut modes = Vec::new();
    for m in (0..=40).step_by(2) {
        for n in (0..=40).step_by(2) {
            if m + n == 0 {
                continue;
            }
            let k = PI * ((m as Real / lx).powi(2) + (n as Real / ly).powi(2)).sqrt();
            let f = frequency(k, depth, g);
            if f <= f_max {
                modes.push(((m, n), f));
            }
        }
    }
    sorted_once(modes)
}

/// The zeros j'_{m,n} of the Bessel function's derivative J_m' for m = 0, 1
/// and n = 1..=6 (Abramowitz & Stegun 1964, table 9.5; J_0' = -J_1, so m =
/// 0's are J_1's zeros).
const BESSEL_PRIME_ZEROS: [[Real; 6]; 2] = [
    [3.83171, 7.01559, 10.17347, 13.32369, 16.47063, 19.61586],
    [1.84118, 5.33144, 8.53632, 11.70600, 14.86359, 18.01553],
];

/// The modes (m, n) of an upright cylindrical tank of `radius`, k = j'_{m,n}
/// / radius: the axisymmetric ones (m = 0) that a jet on the axis excites,
/// and the antisymmetric ones (m = 1) of a bath swinging from side to side,
/// the lowest of all, up to `f_max`, lowest first.
pub fn cylindrical(radius: Real, depth: Real, g: Real, f_max: Real) -> Vec<Mode> {
    let mut modes = Vec::new();
    for (m, zeros) in BESSEL_PRIME_ZEROS.iter().enumerate() {
        for (n, j) in zeros.iter().enumerate() {
            let f = frequency(j / radius, depth, g);
            if f <= f_max {
                modes.push(((m as u32, n as u32 + 1), f));
            }
        }
    }
    sorted_once(modes)
}

fn sorted_once(mut modes: Vec<Mode>) -> Vec<Mode> {
    modes.sort_by(|a, b| a.1.total_cmp(&b.1));
    // A square tank's (m, n) and (n, m) are one frequency: listed once.
    modes.dedup_by(|a, b| (a.1 - b.1).abs() <= 1e-12 * b.1);
    modes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J_m(x) by its power series (converges fast for x < 25).
    fn bessel_j(m: u32, x: Real) -> Real {
        let mut term = (0.5 * x).powi(m as i32) / (1..=m).map(Real::from).product::<Real>();
        let mut sum = term;
        for k in 1..80 {
            term *= -(0.25 * x * x) / (k as Real * (k + m) as Real);
            sum += term;
        }
        sum
    }

    /// The tabulated zeros are zeros of J_m', checked against the series
    /// (J_0' = -J_1, J_1' = (J_0 - J_2) / 2), and increasing.
    #[test]
    fn the_tabulated_zeros_are_zeros_of_the_bessel_derivative() {
        for (m, zeros) in BESSEL_PRIME_ZEROS.iter().enumerate() {
            for &j in zeros {
                let d = if m == 0 {
                    -bessel_j(1, j)
                } else {
                    0.5 * (bessel_j(0, j) - bessel_j(2, j))
                };
                assert!(d.abs() < 2e-5, "J_{m}'({j}) = {d}");
            }
            assert!(zeros.windows(2).all(|w| w[0] < w[1]));
        }
    }

    /// A cylinder's lowest mode is (1, 1) and its lowest axisymmetric one
    /// (0, 1), each from omega^2 = g k tanh(k H) by hand; a deep bath's
    /// frequencies go as sqrt(j').
    #[test]
    fn a_cylinders_modes_follow_the_dispersion_relation() {
        let (r, h, g) = (0.7, 0.47, 9.81);
        let modes = cylindrical(r, h, g, 10.0);
        let by_hand = |j: Real| {
            let k = j / r;
            (g * k * (k * h).tanh()).sqrt() / (2.0 * PI)
        };
        assert_eq!(modes[0].0, (1, 1));
        assert!((modes[0].1 - by_hand(1.84118)).abs() < 1e-12);
        let axisymmetric = modes.iter().find(|m| m.0 == (0, 1)).unwrap();
        assert!((axisymmetric.1 - by_hand(3.83171)).abs() < 1e-12);
        assert!(modes.windows(2).all(|w| w[0].1 < w[1].1));
        assert!(modes.iter().all(|m| m.1 <= 10.0));
        let deep = cylindrical(1.0, 100.0, g, 100.0);
        let ratio = deep[1].1 / deep[0].1;
        let expect = (deep_zero(deep[1].0) / deep_zero(deep[0].0)).sqrt();
        assert!((ratio - expect).abs() < 1e-9, "{ratio} {expect}");
    }

    fn deep_zero((m, n): (u32, u32)) -> Real {
        BESSEL_PRIME_ZEROS[m as usize][n as usize - 1]
    }

    /// The validation tank's lowest mode that a central jet excites, (0, 2)
    /// at 2.05 Hz; only even indices; one of each frequency.
    #[test]
    fn a_square_tanks_even_modes() {
        let modes = rectangular(0.36, 0.36, 0.12, 9.81, 40.0);
        let k = 2.0 * PI / 0.36;
        let f20 = (9.81 * k * (k * 0.12).tanh()).sqrt() / (2.0 * PI);
        assert_eq!(modes[0].0, (0, 2));
        assert!((modes[0].1 - f20).abs() < 1e-12 && (f20 - 2.05).abs() < 0.01);
        assert!(
            modes
                .iter()
                .all(|((m, n), f)| m % 2 == 0 && n % 2 == 0 && *f <= 40.0)
        );
        assert!(modes.windows(2).all(|w| w[0].1 < w[1].1));
    }
}
