//! A free jet's entrainment, carried by the lance particles that meet the
//! bath. A real round jet drags ambient gas along: its momentum flow stays
//! constant while its mass flow grows, so its centre-line speed falls as
//! u_c / u0 = B d0 / x (B = 5.8-5.9, Hussein, Capp & George 1994; 6.06,
//! Panchapakesan & Lumley 1993; x from the exit, where Banks &
//! Chandrasekhara take the virtual origin too). The cavity follows the
//! dynamic pressure rho u_c^2 on the axis. Blown into void, sphdem's
//! particles carry that momentum flux by the spread of their angles
//! (`sources::free_jet_angle`) but keep the exit speed: each meets the bath
//! at u0 instead of u_c, with u0 / u_c times the energy for its momentum,
//! and the cavity came out the deeper the farther the bath (1.35 of the
//! band's deep edge at 17 d0, `converter-water` at 0.49 m).
//!
//! So over the last stretch before the still bath each lance particle
//! takes the inertia u0 / u_c(x) = x / (B d0), at least 1 (within the
//! potential core the far field's u_c would exceed u0), with its momentum
//! kept: it now stands for itself and the ambient gas (of its own density)
//! the jet has entrained, at rest before, and it meets the bath at the free
//! jet's centre-line speed with the momentum it left with. Its density and
//! weight stay its own. Only there, not along the whole path: slowed in
//! flight, the particles crowd closer (the jet's number density grows as
//! its speed falls), their pressure widens the jet and its axis carries too
//! little of the momentum flux (the free-jet case: B = 4.5 at 21 d0,
//! against 5.8-6.1; docs/validation.md, "A jet that slows as it entrains").

use crate::Real;
use crate::math::{dot, sub};

/// The centre-line decay constant B, the middle of the measured 5.8-6.1.
pub const CENTRE_LINE_DECAY: Real = 5.95;

/// One nozzle's free jet as its particles see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeJet {
    pub exit: [Real; 3],
    /// Unit vector of the jet.
    pub axis: [Real; 3],
    /// Momentum diameter sqrt(4 M / (pi rho0 u0^2)) of the nozzle (m).
    pub diameter: Real,
    /// Distance along the axis to where the jet meets the still bath
    /// (infinite without one).
    pub reach: Real,
    /// From this distance along the axis up to `reach` the particles take
    /// their inertia (`Numerics::entrainment_stretch` before the bath).
    pub landing: Real,
}

impl FreeJet {
    /// The distance from the exit along the axis of the point `p`, and its
    /// distance from the axis over that (the tangent of its angle to the
    /// axis, seen from the exit).
    pub fn coordinates(&self, p: [Real; 3]) -> (Real, Real) {
        let d = sub(p, self.exit);
        let x = dot(d, self.axis);
        let r = (dot(d, d) - x * x).max(0.0).sqrt();
        (x, r / x)
    }

    /// The inertia u0 / u_c of a particle of this jet at the distance `x`
    /// from the exit, at least 1; `None` outside the last stretch before the
    /// bath.
    pub fn inertia(&self, x: Real) -> Option<Real> {
        (x >= self.landing && x < self.reach)
            .then(|| (x / (CENTRE_LINE_DECAY * self.diameter)).max(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_particle_meets_the_bath_at_the_free_jets_centre_line_speed() {
        let j = FreeJet {
            exit: [0.0, 0.0, 1.0],
            axis: [0.0, 0.0, -1.0],
            diameter: 0.02,
            reach: 0.5,
            landing: 0.4,
        };
        let (x, tan) = j.coordinates([0.03, 0.04, 0.5]);
        assert!((x - 0.5).abs() < 1e-12 && (tan - 0.1).abs() < 1e-12);
        // At 20 d0, u_c / u0 = B / 20.
        let at = j.inertia(0.4).unwrap();
        assert!((1.0 / at - CENTRE_LINE_DECAY / 20.0).abs() < 1e-12);
        // Not before the last stretch, nor past the bath.
        assert_eq!(j.inertia(0.39), None);
        assert_eq!(j.inertia(0.5), None);
        // Within the potential core (x < B d0) the particle keeps its speed.
        let near = FreeJet { landing: 0.0, ..j };
        assert_eq!(near.inertia(0.1), Some(1.0));
    }
}
