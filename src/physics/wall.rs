//! The wall boundary model: two (or more) layers of wall particles, of
//! which a fluid particle sees
//! * the calibrated mass: a wall particle stands in for the fluid missing
//!   beyond the face, so a particle half a spacing from a flat wall sums
//!   the density of one in the bulk ([`WallProps::calibrate`]);
//! * the mirrored state: in the pair sums a wall particle takes the fluid
//!   particle's density and its pressure raised by the hydrostatic head
//!   between them, never negative ([`mirrored_pressure`]);
//! * a contact pressure rho0 max(c^2, ...) depth / spacing once closer to the
//!   nearest wall particle than at rest ([`WallProps::contact_pressure`]);
//! * a force along the wall normal (towards the particle from the walls'
//!   weighted centroid) once closer to the nearest wall particle than at
//!   rest, less a slack ([`WallProps::normal_push`]);
//! * no slip at the wall face (Morris, Fox & Zhu 1997): the wall particle's
//!   velocity continues the fluid's linearly through the face
//!   ([`no_slip_velocity`]).
//!
//! The force pass (`crate::passes::forces`) applies these per particle.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::pair::{Neighbours, Side};
use crate::Real;
use crate::geometry;
use wide::f64x4;

/// The wall model's constants for one phase.
#[derive(Clone, Debug)]
pub struct WallProps {
    /// Mass a wall particle stands in for, in this phase's sums.
    pub mass: Real,
    /// Distance to the nearest wall particle at rest against a flat wall,
    /// and the contact pressure per metre closer (rho0 c^2 / spacing).
    pub contact_distance: Real,
    pub contact_stiffness: Real,
    /// The phase spacing: a particle closer to the walls than at rest, less
    /// the slack, is pushed back along the wall normal with the contact
    /// pressure over one spacing.
    pub spacing: Real,
    /// How much closer than nominal a particle comes before the normal
    /// force acts (`Numerics::wall_normal_slack_gas` and `_liquid`).
    pub normal_slack: Real,
}

impl WallProps {
    /// The constants of a phase of spacing `dx` and particle `mass` against
    /// `layers` wall layers of spacing `wall_spacing`, for the density
    /// kernel `w(r^2)` of support `h` whose lattice sums (`full`, `half`:
    /// `geometry::lattice_sums`) are given. `stiffness` is the contact
    /// pressure per metre of depth.
    #[allow(clippy::too_many_arguments)]
    pub fn calibrate(
        dx: Real,
        mass: Real,
        h: Real,
        (full, half): (Real, Real),
        wall_spacing: Real,
        layers: u32,
        w: impl Fn(Real) -> Real,
        normal_slack: Real,
        stiffness: Real,
    ) -> Self {
        let walls = geometry::wall_sum(dx, h, wall_spacing, layers, &w);
        // A wall particle stands in for the fluid missing beyond the face,
        // so a particle at the nominal distance dx/2 from a flat wall sums
        // the same density as one in the bulk.
        let mass = if walls > 0.0 {
            mass * (full - half) / walls
        } else {
            0.0
        };
        Self {
            mass,
            contact_distance: 0.5 * (dx + wall_spacing),
            contact_stiffness: stiffness,
            spacing: dx,
            normal_slack,
        }
    }

    /// The push back along the wall normal of a particle of density
    /// `rho_i` whose walls in view sum `sw` = sum W and `swd` = sum W d
    /// (d = x_i - x_wall), `nearest2` the squared distance to the nearest:
    /// the acceleration, if the particle is closer to the nearest wall
    /// particle than at rest less the slack, and the unit wall normal
    /// towards the particle (from the walls' weighted centroid), if walls
    /// are in view.
    ///
    /// The kernel pressure of the wall layers fades as a fast particle
    /// reaches them (the gradient vanishes at r = 0), and a particle level
    /// with the first layer is pushed sideways by it: this force, growing
    /// with the depth inside the rest distance, stops it before it crosses.
    /// The depth is read from the nearest wall particle, which lies as far
    /// from a particle at rest in an edge or a corner as at a face; the
    /// centroid lies nearer there (0.62 and 0.43 of its distance at a face),
    /// and a depth read from it pushed fluid at rest out of the corners
    /// (issue 16). The slack: particles at rest against a wall (compressed,
    /// or off the wall's lattice) feel nothing.
    #[inline(always)]
    pub fn normal_push(
        &self,
        sw: Real,
        swd: [Real; 3],
        nearest2: Real,
        rho_i: Real,
    ) -> (Option<[Real; 3]>, Option<[Real; 3]>) {
        if !(sw > 0.0) {
            return (None, None);
        }
        let c = [swd[0] / sw, swd[1] / sw, swd[2] / sw];
        let dn = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        let depth = self.contact_distance - self.normal_slack - nearest2.sqrt();
        let push = (depth > 0.0 && dn > 0.0).then(|| {
            let k = self.contact_stiffness * depth / (rho_i * self.spacing * dn);
            [k * c[0], k * c[1], k * c[2]]
        });
        (push, (dn > 0.0).then(|| c.map(|v| v / dn)))
    }

    /// The particle's own pressure `pressure`, raised to the contact
    /// pressure when it is closer than at rest to the nearest wall particle
    /// (`nearest2` its squared distance): an under-dense splash, whose own
    /// pressure is zero, cannot sink through the floor.
    #[inline(always)]
    pub fn contact_pressure(&self, pressure: Real, nearest2: Real) -> Real {
        let depth = self.contact_distance - nearest2.sqrt();
        if depth > 0.0 {
            pressure.max(self.contact_stiffness * depth)
        } else {
            pressure
        }
    }

    /// Distance of the wall face in front of the first wall layer: half a
    /// wall spacing.
    #[inline(always)]
    pub fn half_wall_spacing(&self) -> Real {
        self.contact_distance - 0.5 * self.spacing
    }
}

/// The mirrored pressure of four wall particles at offsets `d` = x_i -
/// x_wall: the particle's pressure `p_own` raised by the hydrostatic head
/// -rho_i g . d between them, never negative (walls push, never pull).
#[inline(always)]
pub fn mirrored_pressure(p_own: Real, rho_i: Real, g: [Real; 3], d: [f64x4; 3]) -> f64x4 {
    let splat = f64x4::splat;
    let head = splat(-rho_i) * (splat(g[0]) * d[0] + splat(g[1]) * d[1] + splat(g[2]) * d[2]);
    (splat(p_own) + head).fast_max(f64x4::ZERO)
}

/// The no-slip velocity of four wall particles (velocities `v_w`, offsets
/// `d` from them to the particle): v_B = v_w - (d_B / d_A) (v_A - v_w),
/// with d_A = `d_a` the particle's distance to the face along the unit wall
/// normal `n`, d_B the wall particle's, the ratio capped at `cap` so a
/// particle at the face is not held fast.
#[inline(always)]
pub fn no_slip_velocity(
    v_w: [f64x4; 3],
    v_i: [Real; 3],
    d: [f64x4; 3],
    n: [Real; 3],
    d_a: Real,
    cap: f64x4,
) -> [f64x4; 3] {
    let splat = f64x4::splat;
    let along = d[0] * splat(n[0]) + d[1] * splat(n[1]) + d[2] * splat(n[2]);
    let d_b = (along - splat(d_a)).fast_max(f64x4::ZERO);
    let ratio = if d_a > 0.0 {
        (d_b / splat(d_a)).fast_min(cap)
    } else {
        cap
    };
    [0, 1, 2].map(|k| v_w[k] - ratio * (splat(v_i[k]) - v_w[k]))
}

/// Four wall particles as the pair terms see them: the mass of the
/// calibration, the particle's own density mirrored, the mirrored pressure.
#[inline(always)]
pub fn mirror(
    i: &Side,
    mass: Real,
    viscosity: Real,
    pressure: f64x4,
    vel: [f64x4; 3],
) -> Neighbours {
    let splat = f64x4::splat;
    Neighbours {
        across: false,
        mass,
        viscosity,
        inv_density: splat(i.inv_density),
        pressure_term: pressure * splat(i.inv_density * i.inv_density),
        pressure,
        vel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::kernels::WendlandC2;

    fn props() -> WallProps {
        WallProps {
            mass: 1.0,
            contact_distance: 0.01,
            contact_stiffness: 1e6,
            spacing: 0.01,
            normal_slack: 0.005,
        }
    }

    /// The calibration: a particle half a spacing above a flat wall sums,
    /// over the wall particles with the calibrated mass, exactly the
    /// density the missing half-space of fluid would give.
    #[test]
    fn calibrated_walls_stand_in_for_the_missing_fluid() {
        let (dx, h, ws) = (0.01, 0.025, 0.01);
        let k = WendlandC2::new(h);
        let w = |r2: Real| k.w_r(r2.sqrt());
        let sums = geometry::lattice_sums(dx, h, w);
        let wall = WallProps::calibrate(dx, 1.0, h, sums, ws, 2, w, 0.0, 1.0);
        let walls = geometry::wall_sum(dx, h, ws, 2, |r2: Real| k.w_r(r2.sqrt()));
        assert!((wall.mass * walls - (sums.0 - sums.1)).abs() < 1e-12 * sums.0);
        assert_eq!(wall.contact_distance, 0.01);
    }

    #[test]
    fn walls_push_only_when_closer_than_at_rest() {
        let p = props();
        // The nearest wall particle 0.003 away: 0.002 inside the
        // slack-reduced distance, pushed along the centroid's direction.
        let (push, n) = p.normal_push(2.0, [0.0, 0.0, 0.02], 0.003 * 0.003, 1000.0);
        assert_eq!(n, Some([0.0, 0.0, 1.0]));
        let push = push.expect("pushed");
        assert!((push[2] - 1e6 * 0.002 / (1000.0 * 0.01)).abs() < 1e-9);
        let (far, _) = p.normal_push(2.0, [0.0, 0.0, 0.02], 0.006 * 0.006, 1000.0);
        assert_eq!(far, None);
        assert_eq!(p.normal_push(0.0, [0.0; 3], 0.0, 1000.0), (None, None));
        assert_eq!(p.contact_pressure(5.0, 0.02 * 0.02), 5.0);
        assert!((p.contact_pressure(5.0, 0.009 * 0.009) - 1e6 * (0.01 - 0.009)).abs() < 1e-6);
        assert_eq!(p.contact_pressure(1e9, 0.0), 1e9);
    }

    #[test]
    fn the_mirror_adds_the_head_and_never_pulls() {
        let g = [0.0, 0.0, -10.0];
        // A wall 0.1 m below the particle carries 1000 x 10 x 0.1 more.
        let d = [f64x4::ZERO, f64x4::ZERO, f64x4::splat(0.1)];
        let p = mirrored_pressure(0.0, 1000.0, g, d).to_array()[0];
        assert!((p - 1000.0).abs() < 1e-9);
        let above = [f64x4::ZERO, f64x4::ZERO, f64x4::splat(-0.1)];
        assert_eq!(mirrored_pressure(0.0, 1000.0, g, above).to_array()[0], 0.0);
    }

    /// Linear extrapolation through the face: a wall particle as far behind
    /// the face as the particle is in front takes the opposite velocity of
    /// a fixed wall; one at the face, the wall's.
    #[test]
    fn no_slip_extrapolates_through_the_face() {
        let n = [0.0, 0.0, 1.0];
        let v = |dz: Real| {
            let d = [f64x4::ZERO, f64x4::ZERO, f64x4::splat(dz)];
            no_slip_velocity(
                [f64x4::ZERO; 3],
                [1.0, 0.0, 0.0],
                d,
                n,
                0.01,
                f64x4::splat(1.0),
            )
            .map(|l| l.to_array()[0])
        };
        assert_eq!(v(0.01), [0.0; 3]);
        assert_eq!(v(0.02), [-1.0, 0.0, 0.0]);
        // Deeper than the cap allows: held at -cap.
        assert_eq!(v(0.05), [-1.0, 0.0, 0.0]);
    }
}
