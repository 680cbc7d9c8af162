//! Surface tension by the continuum surface force (CSF, Brackbill et al.
//! 1992) from a colour field that is 1 on the phase's own particles.
//!
//! * The thesis' form (its eq. 2.20), the thesis scheme: F = -sigma lap(c)
//!   n / |n| with n = grad c, where |n| exceeds a threshold
//!   ([`ColourField`], [`ColourField::thesis_force`]).
//! * The curvature form, wcsph: F = sigma kappa a n on each outermost
//!   particle, kappa the mean curvature of a paraboloid fitted through
//!   the outermost particles and a the surface's area the particle stands
//!   for, from their number per area in its tangent plane ([`Cap`],
//!   [`SurfaceFit`], [`csf_acceleration`]); n the unit colour gradient the
//!   continuity pass gathers ([`unit_normal`]).
//!   It replaced kappa = -div(n / |n|), whose estimate was 1.3-1.45 times
//!   too large and so noisy at the surface that a drop of low viscosity
//!   broke up (docs/validation.md).
//!
//! Both are forces per unit volume, divided by rho_i for the acceleration.

use crate::Real;
use crate::physics::kernels::Poly6;
use wide::f64x4;

/// The unit normal n / |n| where |n| exceeds the surface threshold `thr`
/// (the surface band); None inside the bulk.
#[inline(always)]
pub fn unit_normal(n: [Real; 3], thr: Real) -> Option<[Real; 3]> {
    let m2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if m2 > thr * thr {
        let inv = 1.0 / m2.sqrt();
        Some([n[0] * inv, n[1] * inv, n[2] * inv])
    } else {
        None
    }
}

/// The thesis' colour field of a particle, summed lane by lane over its own
/// phase: n = sum V_j grad W_ij and lap(c) = sum V_j lap W_ij (poly6), the
/// particle itself included (without it the bulk value is not zero).
#[derive(Clone, Copy)]
pub struct ColourField {
    normal: [f64x4; 3],
    laplacian: f64x4,
}

impl Default for ColourField {
    fn default() -> Self {
        Self {
            normal: [f64x4::ZERO; 3],
            laplacian: f64x4::ZERO,
        }
    }
}

impl ColourField {
    /// Adds four neighbours of volumes `vol` (zero in padding lanes) at
    /// offsets `d`, `r2` = |d|^2 within the support.
    #[inline(always)]
    pub fn add(&mut self, colour: &Poly6, vol: f64x4, d: [f64x4; 3], r2: f64x4) {
        let (gf, lp) = colour.grad_and_laplacian_inside4(r2);
        let gfc = vol * gf;
        for (n, d) in self.normal.iter_mut().zip(d) {
            *n += gfc * d;
        }
        self.laplacian += vol * lp;
    }

    /// (n, lap(c)), the lanes summed in a fixed order.
    #[inline(always)]
    pub fn sums(&self, lane_sum: impl Fn(f64x4) -> Real) -> ([Real; 3], Real) {
        (self.normal.map(&lane_sum), lane_sum(self.laplacian))
    }

    /// Thesis eq. 2.20 as an acceleration: -sigma lap(c) n / (|n| rho_i),
    /// from the sums `n` (with |n|^2 = `n2`) and `lap`.
    #[inline(always)]
    pub fn thesis_force(sigma: Real, n: [Real; 3], n2: Real, lap: Real, rho_i: Real) -> [Real; 3] {
        let k = -sigma * lap / (n2.sqrt() * rho_i);
        [k * n[0], k * n[1], k * n[2]]
    }
}

/// Whether a surface particle is outermost: no particle of its phase lies
/// more than a depth further out along its normal within a width of it
/// sideways (the cap outside it is empty; `Numerics::outermost_depth` and
/// `outermost_width`, in spacings). The outermost
/// particles carry the surface whose curvature [`SurfaceFit`] measures; a
/// particle a layer in has one of them above it.
#[derive(Clone, Copy)]
pub struct Cap {
    inward: [Real; 3],
    depth: Real,
    lateral2: Real,
    covered: bool,
}

impl Cap {
    /// For a particle of unit normal `inward` (pointing into the fluid):
    /// the cap `depth` deep and `width` wide (lengths).
    pub fn new(inward: [Real; 3], depth: Real, width: Real) -> Self {
        Self {
            inward,
            depth,
            lateral2: width * width,
            covered: false,
        }
    }

    /// Adds a neighbour at offset `d` = x_i - x_j, `r2` = |d|^2.
    #[inline(always)]
    pub fn add(&mut self, d: [Real; 3], r2: Real) {
        // x_j - x_i along the outward normal is d . inward.
        let out = dot(d, self.inward);
        if out > self.depth && r2 - out * out < self.lateral2 {
            self.covered = true;
        }
    }

    pub fn outermost(&self) -> bool {
        !self.covered
    }
}

/// The mean curvature of the surface through an outermost particle: the
/// least-squares paraboloid z = A (u^2 + v^2) + B u + C v through the
/// particle itself and its outermost neighbours, in the particle's tangent
/// frame (u, v) with z along its inward normal, kernel-weighted; kappa = 4 A
/// (a sphere of radius R: z = rho^2 / (2 R), kappa = 2 / R). Through the
/// particle, not beside it: a particle standing out of its neighbours'
/// surface reads their surface bent away from it, a larger kappa, and is
/// pulled back, which holds the surface smooth at the particle scale. The
/// slope terms take up the normal's error.
///
/// The same neighbours give the area: 1 / sum_j W2(rho_ij), W2 the 2D
/// Wendland C2 kernel of the support on the distances in the tangent
/// plane, the particle itself included (dx^2 on a flat lattice face).
#[derive(Clone, Copy)]
pub struct SurfaceFit {
    frame: [[Real; 3]; 3],
    normal: [[Real; 3]; 3],
    rhs: [Real; 3],
    count: usize,
    support: Real,
    per_area: Real,
}

impl SurfaceFit {
    /// The fit around a particle of unit normal `inward`, its neighbours
    /// within `support`.
    pub fn new(inward: [Real; 3], support: Real) -> Self {
        let seed = if inward[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let along = dot(seed, inward);
        let e1 = unit([
            seed[0] - along * inward[0],
            seed[1] - along * inward[1],
            seed[2] - along * inward[2],
        ]);
        let e2 = [
            inward[1] * e1[2] - inward[2] * e1[1],
            inward[2] * e1[0] - inward[0] * e1[2],
            inward[0] * e1[1] - inward[1] * e1[0],
        ];
        Self {
            frame: [e1, e2, inward],
            normal: [[0.0; 3]; 3],
            rhs: [0.0; 3],
            count: 0,
            support,
            per_area: wendland_2d(0.0, support),
        }
    }

    /// Adds an outermost neighbour of weight `w` at offset `d` = x_i - x_j.
    #[inline(always)]
    pub fn add(&mut self, w: Real, d: [Real; 3]) {
        let o = [-d[0], -d[1], -d[2]];
        let [u, v, z] = self.frame.map(|e| dot(o, e));
        let f = [u * u + v * v, u, v];
        self.per_area += wendland_2d(f[0].sqrt(), self.support);
        for r in 0..3 {
            for c in 0..3 {
                self.normal[r][c] += w * f[r] * f[c];
            }
            self.rhs[r] += w * f[r] * z;
        }
        self.count += 1;
    }

    /// The curvature of the fluid's surface, half a spacing outside the
    /// outermost particles' centres (a sphere of radius R through the
    /// centres bounds a drop of R + spacing / 2): kappa / (1 + kappa
    /// spacing / 4), within +-`bound` (`Numerics::curvature_bound` / h:
    /// without it a cube's corners and a drop's roughest particles read
    /// curvatures of order 1 / dx and are flung off). None with fewer than
    /// four neighbours (three unknowns) or a singular fit.
    pub fn curvature(&self, spacing: Real, bound: Real) -> Option<Real> {
        if self.count < 4 {
            return None;
        }
        let a = solve3(self.normal, self.rhs)?[0];
        let kappa = 4.0 * a;
        let scaled = 1.0 + kappa * spacing / 4.0;
        (scaled > 0.0).then(|| (kappa / scaled).clamp(-bound, bound))
    }

    /// kappa a: the [`curvature`](Self::curvature) times the area of the
    /// fluid's surface the particle stands for, the centres' area taken
    /// out to the surface half a spacing further (a sphere's: (R / (R -
    /// spacing / 2))^2 = 1 / (1 - kappa spacing / 4)^2).
    pub fn curvature_area(&self, spacing: Real, bound: Real) -> Option<Real> {
        let kappa = self.curvature(spacing, bound)?;
        let out = 1.0 - kappa * spacing / 4.0;
        Some(kappa * self.area() / (out * out))
    }

    /// The area of the centres' surface the particle stands for.
    pub fn area(&self) -> Real {
        1.0 / self.per_area
    }
}

/// The 2D Wendland C2 kernel of support `h` at distance `r`.
fn wendland_2d(r: Real, h: Real) -> Real {
    let q = r / h;
    if q < 1.0 {
        let t = (1.0 - q) * (1.0 - q);
        7.0 / (std::f64::consts::PI * h * h) * t * t * (1.0 + 4.0 * q)
    } else {
        0.0
    }
}

/// Where the curvature CSF was measured to hold a drop for 20 capillary
/// times released at rest, and the `droplet` cube through its large
/// swing (the map redrawn at stop 40 with the outermost-only force:
/// docs/validation.md, "Where the curvature CSF holds"): the kernel's
/// support over the spacing, the particle-scale Ohnesorge number mu /
/// sqrt(rho sigma dx), and the capillary stiffness rho c0^2 dx / sigma,
/// each at least this. At h = 3 dx the cube holds its swing at the corner
/// (Oh_dx 0.014, stiffness 30) and sheds 3 of its 8,000 particles at
/// (0.014, 20); drops at rest held down to Oh_dx 0.007 and a stiffness of
/// 10. At h = 2.5 dx drops at rest hold down to Oh_dx 0.014 and a
/// stiffness of 20 (and up to 500), but the cube's swing sheds (6 to 55
/// particles), and at 2.2 dx a drop at rest atomises. The issue's
/// Ohnesorge 0.01 at 8 spacings is Oh_dx 0.028.
pub const HOLDS_SUPPORT: Real = 3.0;
pub const HOLDS_PARTICLE_OHNESORGE: Real = 0.014;
pub const HOLDS_STIFFNESS: Real = 30.0;

/// mu / sqrt(rho sigma dx): viscous against capillary time at the
/// particle scale, where the CSF's noise lives.
pub fn particle_ohnesorge(viscosity: Real, rest_density: Real, sigma: Real, dx: Real) -> Real {
    viscosity / (rest_density * sigma * dx).sqrt()
}

/// rho c0^2 dx / sigma: the equation of state's stiffness against the
/// capillary pressure at the particle scale.
pub fn capillary_stiffness(rest_density: Real, sound_speed: Real, sigma: Real, dx: Real) -> Real {
    rest_density * sound_speed * sound_speed * dx / sigma
}

/// The CSF as an acceleration of an outermost particle of mass `mass`:
/// sigma kappa a n / m, `kappa_area` the fit's kappa a
/// ([`SurfaceFit::curvature_area`]) and `inward` the unit normal, so that
/// the outermost particles carry sigma kappa per unit area of the surface
/// between them. Only they feel it. Until stop 39 every surface particle
/// did, 2 sigma kappa n / rho (the colour gradient n, a layer in the
/// outermost neighbours' mean kappa): the particles a layer in were pushed
/// by the outermost ones' positions without pushing back, and that one-way
/// coupling did steady work (5e-4 W on the oscillating validation drop)
/// that grew its shape mode (docs/validation.md, "The CSF's work").
#[inline(always)]
pub fn csf_acceleration(sigma: Real, kappa_area: Real, inward: [Real; 3], mass: Real) -> [Real; 3] {
    let k = sigma * kappa_area / mass;
    [k * inward[0], k * inward[1], k * inward[2]]
}

#[inline(always)]
fn dot(a: [Real; 3], b: [Real; 3]) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(v: [Real; 3]) -> [Real; 3] {
    let m = dot(v, v).sqrt();
    [v[0] / m, v[1] / m, v[2] / m]
}

/// Cramer's rule; None where the system is singular.
fn solve3(m: [[Real; 3]; 3], b: [Real; 3]) -> Option<[Real; 3]> {
    let det = |m: [[Real; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    let scale = m[0][0] * m[1][1] * m[2][2];
    if d.is_nan() || d.abs() <= 1e-12 * scale.abs() {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = m;
        for r in 0..3 {
            mk[r][k] = b[r];
        }
        *xk = det(mk) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::kernels::WendlandC2;

    /// A relaxed drop of radius `radius` (spacing 1): three shells of
    /// Fibonacci points, one a spacing apart, each a spacing from the next,
    /// the outermost half a spacing inside the surface.
    fn shells(radius: Real) -> Vec<[Real; 3]> {
        let golden = std::f64::consts::PI * (3.0 - 5.0f64.sqrt());
        let mut points = vec![];
        for layer in 0..3 {
            let r = radius - 0.5 - layer as Real;
            let n = (4.0 * std::f64::consts::PI * r * r).round() as usize;
            for k in 0..n {
                let z = 1.0 - (2 * k + 1) as Real / n as Real;
                let s = (1.0 - z * z).sqrt();
                let phi = golden * k as Real;
                points.push([r * s * phi.cos(), r * s * phi.sin(), r * z]);
            }
        }
        points
    }

    fn offset(a: [Real; 3], b: [Real; 3]) -> [Real; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    /// Which of `points` are outermost with the inward normals `normals`,
    /// and the fitted curvature of those (h = 2.6 spacings, Wendland).
    fn fitted(points: &[[Real; 3]], normals: &[[Real; 3]]) -> Vec<Option<Real>> {
        let h = 2.6;
        let k = WendlandC2::new(h);
        let near = |i: usize| {
            (0..points.len())
                .filter(move |&j| j != i)
                .filter_map(move |j| {
                    let d = offset(points[i], points[j]);
                    let r2 = dot(d, d);
                    (r2 < h * h).then_some((j, d, r2))
                })
        };
        let outermost: Vec<bool> = (0..points.len())
            .map(|i| {
                let mut cap = Cap::new(normals[i], 0.5, 1.5);
                near(i).for_each(|(_, d, r2)| cap.add(d, r2));
                cap.outermost()
            })
            .collect();
        (0..points.len())
            .map(|i| {
                outermost[i].then(|| {
                    let mut fit = SurfaceFit::new(normals[i], h);
                    near(i)
                        .filter(|&(j, _, _)| outermost[j])
                        .for_each(|(_, d, r2)| fit.add(k.w_r(r2.sqrt()), d));
                    fit.curvature(1.0, 1.0 / h)
                })?
            })
            .collect()
    }

    /// A relaxed drop of 10 spacings' radius (the issue's) with its exact
    /// normals: every point of its outer shell is outermost, and the
    /// fitted curvature is the sphere's, 2 / R, within 5 % at each of them.
    #[test]
    fn the_fit_through_a_drops_outermost_points_reads_two_over_its_radius() {
        let radius = 10.0;
        let points = shells(radius);
        let normals: Vec<_> = points
            .iter()
            .map(|p| {
                let r = dot(*p, *p).sqrt();
                [-p[0] / r, -p[1] / r, -p[2] / r]
            })
            .collect();
        let outer = (4.0 * std::f64::consts::PI * 9.5f64 * 9.5).round() as usize;
        let kappas = fitted(&points, &normals);
        assert!(kappas[..outer].iter().all(|k| k.is_some()));
        assert!(kappas[outer..].iter().all(|k| k.is_none()));
        for k in kappas.into_iter().flatten() {
            let ratio = k * radius / 2.0;
            assert!((ratio - 1.0).abs() < 0.05, "kappa R / 2 = {ratio}");
        }
    }

    /// On a flat lattice face (spacing 1, h = 3) the top layer's particle
    /// stands for one spacing squared of surface, within 2 %.
    #[test]
    fn a_flat_faces_particle_stands_for_a_spacing_squared() {
        let h = 3.0;
        let k = WendlandC2::new(h);
        let mut fit = SurfaceFit::new([0.0, 0.0, -1.0], h);
        for i in -4..=4 {
            for j in -4..=4 {
                let d = [-(i as Real), -(j as Real), 0.0];
                let r2 = dot(d, d);
                if (i, j) != (0, 0) && r2 < h * h {
                    fit.add(k.w_r(r2.sqrt()), d);
                }
            }
        }
        assert!((fit.area() - 1.0).abs() < 0.02, "area {}", fit.area());
    }

    /// A flat lattice face: only its top layer is outermost, and it reads
    /// no curvature; its centre particle lifted by a fifth of a spacing
    /// reads a positive one (pulled back in) and its neighbours a negative.
    #[test]
    fn a_flat_face_is_flat_and_a_lifted_particle_is_pulled_back() {
        let mut points = vec![];
        for i in -4..=4 {
            for j in -4..=4 {
                for k in -3..=0 {
                    points.push([i as Real, j as Real, k as Real]);
                }
            }
        }
        let down = vec![[0.0, 0.0, -1.0]; points.len()];
        let centre = points.iter().position(|p| *p == [0.0, 0.0, 0.0]).unwrap();
        let beside = points.iter().position(|p| *p == [1.0, 0.0, 0.0]).unwrap();
        let below = points.iter().position(|p| *p == [0.0, 0.0, -1.0]).unwrap();
        let flat = fitted(&points, &down);
        assert!(flat[centre].unwrap().abs() < 1e-9);
        assert!(flat[below].is_none(), "a layer in is not outermost");
        points[centre][2] = 0.2;
        let lifted = fitted(&points, &down);
        assert!(lifted[centre].unwrap() > 0.1, "{:?}", lifted[centre]);
        assert!(lifted[beside].unwrap() < 0.0, "{:?}", lifted[beside]);
    }

    #[test]
    fn only_the_surface_band_has_a_unit_normal() {
        assert_eq!(unit_normal([0.0, 0.0, 2.0], 1.0), Some([0.0, 0.0, 1.0]));
        assert_eq!(unit_normal([0.0, 0.5, 0.0], 1.0), None);
    }

    /// Eq. 2.20 points along -lap(c) n: at a convex surface lap(c) < 0 and n
    /// points inwards, so the force pulls the particle in.
    #[test]
    fn the_thesis_force_pulls_along_the_inward_normal_where_lap_c_is_negative() {
        let f = ColourField::thesis_force(2.0, [0.0, 0.0, -3.0], 9.0, -5.0, 1000.0);
        assert!(f[2] < 0.0 && f[0] == 0.0);
        assert!((f[2] - (-2.0 * -5.0 / (3.0 * 1000.0) * -3.0)).abs() < 1e-15);
    }
}
