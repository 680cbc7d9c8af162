//! How deep a gas jet digs into the bath: its momentum number and the
//! Banks-Chandrasekhara cavity depth (the validation's and the run
//! report's reference).

use crate::Real;
use std::f64::consts::PI;

/// Momentum number J = M / (rho_l g h^3) of a jet of momentum flow `m_flow`
/// from height `lance_height` above the bath.
pub fn momentum_number(m_flow: Real, rho_liquid: Real, g: Real, lance_height: Real) -> Real {
    m_flow / (rho_liquid * g * lance_height.powi(3))
}

/// Cavity depth n (m) from Banks and Chandrasekhara's
/// J = pi / (2 K^2) (n/h) (1 + n/h)^2, for momentum number `j`, jet constant
/// `k` and lance height `h`.
pub fn banks_chandrasekhara_depth(j: Real, k: Real, h: Real) -> Real {
    let c = 2.0 * k * k * j / PI;
    // x (1 + x)^2 is increasing and convex for x >= 0, so Newton from an upper
    // bound of the root decreases monotonically to it: stop when it stalls.
    let mut x = c.min(c.cbrt());
    loop {
        let f = x * (1.0 + x).powi(2) - c;
        let df = (1.0 + x) * (1.0 + 3.0 * x);
        let next = x - f / df;
        if !(next < x) {
            return x * h;
        }
        x = next;
    }
}

/// Banks & Chandrasekhara's jet constants: K = 6.4 gives the shallowest
/// cavity of the band, K = 7.8 the deepest.
pub const K_BAND: (Real, Real) = (6.4, 7.8);

/// The cavity one jet should dig by Banks & Chandrasekhara, applied along
/// its own axis: momentum flow `m_flow` over the path `path` from the exit
/// to the still bath, the depth along the axis projected on the vertical
/// with `cos` (cos of the axis' angle from the vertical).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JetBand {
    /// J = M / (rho_l g L^3), L the path.
    pub momentum_number: Real,
    /// Vertical depths (m) at K = 6.4 and at K = 7.8.
    pub shallow: Real,
    pub deep: Real,
}

impl JetBand {
    pub fn new(m_flow: Real, rho_liquid: Real, g: Real, path: Real, cos: Real) -> Self {
        let j = momentum_number(m_flow, rho_liquid, g, path);
        Self {
            momentum_number: j,
            shallow: cos * banks_chandrasekhara_depth(j, K_BAND.0, path),
            deep: cos * banks_chandrasekhara_depth(j, K_BAND.1, path),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn banks_chandrasekhara_depths_match_the_validation_table() {
        let j = momentum_number(0.0958, 998.0, 9.81, 0.05);
        assert!((j - 7.8e-2).abs() < 1e-3, "J = {j}");
        for (h, n64, n75) in [
            (0.05, 0.035, 0.042),
            (0.1, 0.018, 0.023),
            (0.2, 0.006, 0.008),
        ] {
            let j = momentum_number(0.0958, 998.0, 9.81, h);
            for (k, want) in [(6.4, n64), (7.5, n75)] {
                let n = banks_chandrasekhara_depth(j, k, h);
                assert!((n - want).abs() < 1e-3, "h {h}, K {k}: {n}");
                let x = n / h;
                let back = PI / (2.0 * k * k) * x * (1.0 + x).powi(2);
                assert!((back - j).abs() < 1e-12 * j);
            }
        }
        assert_eq!(banks_chandrasekhara_depth(0.0, 6.4, 0.1), 0.0);
    }

    #[test]
    fn a_vertical_jets_band_is_the_relation_itself_and_deeper_at_higher_k() {
        let b = JetBand::new(0.0958, 998.0, 9.81, 0.1, 1.0);
        assert!((b.momentum_number - 9.8e-3).abs() < 1e-4);
        assert!((b.shallow - 0.018).abs() < 1e-3 && b.deep > b.shallow);
        // Inclined: the same jet along a longer path digs shallower.
        let cos = 15f64.to_radians().cos();
        let t = JetBand::new(0.0958, 998.0, 9.81, 0.1 / cos, cos);
        assert!(t.shallow < b.shallow && t.momentum_number < b.momentum_number);
    }
}
