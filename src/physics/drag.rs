//! The drag of a gas dispersed in a liquid as bubbles (`"dispersed"` in
//! the interaction table): each gas particle is a bubble of its own rest
//! volume V, far below what the liquid's particles resolve, so the liquid
//! is not pushed aside particle by particle (the DEM contact) but flows
//! through the bubble's place, and the two exchange momentum by drag, as
//! in the Euler-Lagrange (discrete bubble) models of gas-stirred ladles.
//!
//! On the bubble: F = f 1/2 rho_l C_d (pi d^2 / 4) |u| u, u = v_l - v_i
//! the liquid's velocity at the bubble (its kernel average) relative to
//! the bubble's, d = (6 V / pi)^(1/3) the bubble's equivalent diameter, f
//! the immersed part (`physics::buoyancy::Immersion`). With the buoyancy
//! rho_l V g a bubble rises at sqrt(4 g d / (3 C_d)); C_d = 8/3 gives Davies
//! & Taylor's 0.71 sqrt(g d) (`Numerics::bubble_drag_coefficient`). The
//! liquid feels -F, shared among the bubble's liquid neighbours by their
//! kernel weights, so momentum is exchanged exactly. As the contact's
//! friction, the drag never reverses the slip within a step: at most
//! m* |u| / dt, m* the bubble's inertia with its added mass (a bubble
//! fired into the liquid faster than its own relaxation time allows stops
//! in one step instead of oscillating).

use crate::Real;

/// The diameter of the bubbles a nozzle blowing `q` (m^3/s) forms under
/// gravity `g` in the bubbling regime: V_b = 1.378 q^1.2 g^-0.6 (Davidson &
/// Schuler 1960, an inviscid liquid; Kumar & Kuloor 1970 review it), and
/// d = (6 V_b / pi)^(1/3). A tuyere's dispersed gas is seeded over a disc
/// this wide: the gas of one forming bubble, spread over its particles.
pub fn detached_bubble_diameter(q: Real, g: Real) -> Real {
    let volume = 1.378 * q.powf(1.2) * g.powf(-0.6);
    (6.0 * volume / std::f64::consts::PI).cbrt()
}

/// The drag law of one gas phase in a liquid.
#[derive(Clone, Copy, Debug)]
pub struct BubbleDrag {
    /// 1/2 rho_l C_d pi d^2 / 4 (kg/m): F = factor f |u| u.
    factor: Real,
}

impl BubbleDrag {
    /// Bubbles of rest volume `volume` in a liquid of density `rho_l`, drag
    /// coefficient `cd`.
    pub fn new(volume: Real, rho_l: Real, cd: Real) -> Self {
        let d = (6.0 * volume / std::f64::consts::PI).cbrt();
        Self {
            factor: 0.5 * rho_l * cd * 0.25 * std::f64::consts::PI * d * d,
        }
    }

    /// The force on a bubble of inertia `inertia` (kg, with its added
    /// mass) whose part `f` is immersed, the liquid moving at `u` relative
    /// to it, over a step `dt` (0: no step yet, no cap).
    #[inline]
    pub fn force(&self, f: Real, u: [Real; 3], inertia: Real, dt: Real) -> [Real; 3] {
        let speed = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        let mut k = self.factor * f * speed;
        if dt > 0.0 {
            k = k.min(inertia / dt);
        }
        u.map(|c| k * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where the drag balances the buoyancy rho_l V g, the bubble rises at
    /// Davies & Taylor's 0.71 sqrt(g d) with C_d = 8/3.
    /// 5 l/min from one nozzle in water forms bubbles of about 20 mm.
    #[test]
    fn a_nozzle_forms_bubbles_of_davidson_and_schulers_size() {
        let d = detached_bubble_diameter(8.3e-5, 9.81);
        assert!((d - 0.0203).abs() < 2e-4, "{d}");
    }

    #[test]
    fn the_terminal_speed_is_davies_and_taylors() {
        let (v, rho, g): (Real, Real, Real) = (1e-6, 998.0, 9.81);
        let drag = BubbleDrag::new(v, rho, 8.0 / 3.0);
        let d = (6.0 * v / std::f64::consts::PI).cbrt();
        // sqrt(4 g d / (3 C_d)) = sqrt(g d / 2) = 0.707 sqrt(g d).
        let u = (0.5 * g * d).sqrt();
        let f = drag.force(1.0, [0.0, 0.0, u], 1.0, 1e-4);
        assert!(
            (f[2] / (rho * v * g) - 1.0).abs() < 1e-9,
            "{}",
            f[2] / (rho * v * g)
        );
        assert_eq!(drag.force(0.5, [0.0, 0.0, u], 1.0, 1e-4)[2], 0.5 * f[2]);
        // A light bubble far off the liquid's speed: stopped, not reversed.
        let fast = drag.force(1.0, [0.0, 0.0, 100.0], 1e-5, 1e-4);
        assert!((fast[2] - 1e-5 * 100.0 / 1e-4).abs() < 1e-12);
        assert!(drag.force(1.0, [0.0, 0.0, 100.0], 1e-5, 0.0)[2] > fast[2]);
    }
}
