//! Gas sources: the oxygen lance (a star of nozzles above the bath, thesis
//! section 5.6) and bottom-stirring tuyeres. An [`Emitter`] seeds gas particles
//! on each nozzle's exit disc in batches, at the mean rate and momentum flow the
//! case asks for, deterministically from a seed.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod jet;

use crate::Real;
use crate::case::{Invalid, LanceCfg, Spread, TuyereCfg};
use crate::math::{add, cross, dot, scale, sub};
use crate::physics::entrainment::FreeJet;
pub use jet::{JetBand, K_BAND, banks_chandrasekhara_depth, momentum_number};
use rand_pcg::Pcg64;
use rand_pcg::rand_core::Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One nozzle exit: a disc perpendicular to `axis` centred on `exit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Nozzle {
    pub exit: [Real; 3],
    /// Unit vector of the jet.
    pub axis: [Real; 3],
    /// Unit vectors spanning the exit disc.
    e1: [Real; 3],
    e2: [Real; 3],
}

/// Where a nozzle's axis meets the still bath.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Landing {
    /// The point of the axis on the still bath level.
    pub point: [Real; 3],
    /// Distance along the axis from the exit to it: h / cos(theta).
    pub path: Real,
    /// cos(theta), theta the axis' angle from the downward vertical.
    pub cos: Real,
}

impl Nozzle {
    /// Where the axis meets the level `level`; `None` when it never does
    /// (the exit at or below it, or the axis not pointing down).
    pub fn landing(&self, level: Real) -> Option<Landing> {
        let (cos, height) = (-self.axis[2], self.exit[2] - level);
        if !(cos > 0.0 && height > 0.0) {
            return None;
        }
        let path = height / cos;
        Some(Landing {
            point: add(self.exit, scale(self.axis, path)),
            path,
            cos,
        })
    }

    fn new(exit: [Real; 3], axis: [Real; 3], e1: [Real; 3]) -> Self {
        Self {
            exit,
            axis,
            e1,
            e2: cross(axis, e1),
        }
    }
}

/// What the lance and tuyere constructors share.
struct Jet<'a> {
    phase: &'a str,
    nozzles: Vec<Nozzle>,
    diameter: Real,
    speed: Real,
    spread: Spread,
    /// Particles per second; `None`: every point of the disc pattern each batch.
    rate: Option<Real>,
    start_time: Real,
    end_time: Option<Real>,
}

/// Seeds gas particles; the whole state serializes for checkpoints.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Emitter {
    phase: String,
    nozzles: Vec<Nozzle>,
    /// Offsets on the exit disc along (e1, e2), farthest-point first so that
    /// any run of consecutive entries is spread over the disc.
    pattern: Vec<[Real; 2]>,
    speed: Real,
    /// The uniform spread's half-width, or the Gaussian's standard
    /// deviation, per transverse axis (m/s).
    spread: Real,
    /// Not in the checkpoint format (version 1 predates it): a resumed run
    /// takes it from the case, [`Emitter::with_spread_of`].
    #[serde(skip)]
    law: SpreadLaw,
    mass: Real,
    /// Batch interval: the last batch has moved one spacing from the exit.
    tau: Real,
    /// Mean particles per batch, all nozzles together.
    per_batch: Real,
    start_time: Real,
    end_time: Option<Real>,
    rng: Pcg64,
    /// Index of the next batch, due at start_time + batch * tau. The rounding
    /// of per_batch is carried by it: batches 0..k hold floor(k per_batch).
    batch: u64,
}

impl Emitter {
    /// A lance seeding particles of mass `gas_particle_mass` at `gas_spacing`;
    /// `bath_level` is the still bath height that `height` is measured from.
    /// Emitters built with the same seed differ through `index`.
    pub fn lance(
        cfg: &LanceCfg,
        gas_particle_mass: Real,
        gas_spacing: Real,
        bath_level: Real,
        seed: u64,
        index: u64,
    ) -> Result<Self, String> {
        cfg.check().map_err(describe)?;
        let tip_z = match (cfg.tip_z, cfg.height) {
            (Some(z), _) => z,
            (None, h) => bath_level + h.expect("validated: tip_z or height"),
        };
        let n = cfg.nozzles as Real;
        let inc = cfg.inclination_deg.to_radians();
        let nozzles = (0..cfg.nozzles)
            .map(|k| {
                let phi = 2.0 * PI * k as Real / n;
                let (s, c) = phi.sin_cos();
                let r = cfg.nozzle_circle_radius;
                Nozzle::new(
                    [cfg.axis[0] + r * c, cfg.axis[1] + r * s, tip_z],
                    [inc.sin() * c, inc.sin() * s, -inc.cos()],
                    // Tangential, so the pattern turns with the star.
                    [-s, c, 0.0],
                )
            })
            .collect();
        let real_speed = cfg
            .flow_rate
            .map(|q| q / (n * PI * cfg.nozzle_diameter.powi(2) / 4.0));
        let speed = cfg
            .speed
            .or(real_speed)
            .expect("validated: speed or flow_rate");
        let rate = match (cfg.rate, cfg.mass_rate, cfg.flow_rate, cfg.gas_density) {
            (Some(r), ..) => Some(r),
            (_, Some(mr), ..) => Some(mr / gas_particle_mass),
            // Match the real momentum flow rho_g Q u0 with the simulated R m u.
            (.., Some(q), Some(rho)) => {
                let u0 = real_speed.expect("flow_rate given");
                Some(rho * q * u0 / (gas_particle_mass * speed))
            }
            _ => None,
        };
        Self::build(
            Jet {
                phase: &cfg.phase,
                nozzles,
                diameter: cfg.nozzle_diameter,
                speed,
                spread: cfg.spread(),
                rate,
                start_time: cfg.start_time,
                end_time: cfg.end_time,
            },
            gas_particle_mass,
            gas_spacing,
            seed,
            index,
        )
    }

    /// A tuyere; `exit_diameter` the disc it seeds over (its diameter, or
    /// wider: the bubbles a dispersed gas forms there); see
    /// [`Emitter::lance`] for the other arguments.
    pub fn tuyere(
        cfg: &TuyereCfg,
        exit_diameter: Real,
        gas_particle_mass: Real,
        gas_spacing: Real,
        seed: u64,
        index: u64,
    ) -> Result<Self, String> {
        cfg.check().map_err(describe)?;
        let axis = scale(
            cfg.direction,
            1.0 / dot(cfg.direction, cfg.direction).sqrt(),
        );
        let helper = if axis[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let e1 = cross(axis, helper);
        let e1 = scale(e1, 1.0 / dot(e1, e1).sqrt());
        Self::build(
            Jet {
                phase: &cfg.phase,
                nozzles: vec![Nozzle::new(cfg.position, axis, e1)],
                diameter: exit_diameter,
                speed: cfg.speed,
                spread: Spread::Uniform(cfg.speed_spread),
                rate: cfg.particle_rate(gas_particle_mass),
                start_time: cfg.start_time,
                end_time: cfg.end_time,
            },
            gas_particle_mass,
            gas_spacing,
            seed,
            index,
        )
    }

    fn build(jet: Jet, mass: Real, spacing: Real, seed: u64, index: u64) -> Result<Self, String> {
        if !(mass > 0.0 && mass.is_finite()) {
            return Err(format!(
                "the gas particle mass must be positive, got {mass}"
            ));
        }
        if !(spacing > 0.0 && spacing.is_finite()) {
            return Err(format!("the gas spacing must be positive, got {spacing}"));
        }
        let pattern = disc_pattern(jet.diameter, spacing);
        let points = pattern.len() as Real;
        let n = jet.nozzles.len() as Real;
        let tau = spacing / jet.speed;
        let per_batch = jet.rate.map_or(points * n, |r| r * tau);
        let need = (per_batch.ceil() / n).ceil();
        if need > points {
            return Err(format!(
                "the rate needs {need} particles per batch on each nozzle but an exit \
                 disc of diameter {} holds only {points} at spacing {spacing}: \
                 lower the rate, widen the nozzle or raise the speed",
                jet.diameter
            ));
        }
        let (law, spread) = match jet.spread {
            Spread::Uniform(half) => (SpreadLaw::Uniform, half),
            Spread::FreeJet(rate) => (SpreadLaw::Gaussian, free_jet_angle(rate) * jet.speed),
        };
        Ok(Self {
            phase: jet.phase.to_string(),
            nozzles: jet.nozzles,
            pattern,
            speed: jet.speed,
            spread,
            law,
            mass,
            tau,
            per_batch,
            start_time: jet.start_time,
            end_time: jet.end_time,
            rng: stream_rng(seed, index),
            batch: 0,
        })
    }

    /// Appends the (position, velocity) of the particles seeded in
    /// [time, time + dt), positioned at time + dt, one batch at a time: each
    /// is offered to `place` (its particles, the last ones of `out`, and the
    /// nozzle of each) and kept when it returns true. A batch it declines (no room at the exit
    /// yet, a tuyere under a bath) is taken back and waits, with every batch
    /// after it, for a later step, when it leaves the exit at that step's
    /// start: delayed, never lost, so the delivered mass follows the rate.
    pub fn emit(
        &mut self,
        time: Real,
        dt: Real,
        out: &mut Vec<([Real; 3], [Real; 3])>,
        mut place: impl FnMut(&[([Real; 3], [Real; 3])], &[usize]) -> bool,
    ) {
        let now = time + dt;
        let mut nozzle_of = Vec::new();
        let n = self.nozzles.len() as u64;
        let points = self.pattern.len() as u64;
        loop {
            let t = self.start_time + self.batch as Real * self.tau;
            if !(t < now) || self.end_time.is_some_and(|e| t >= e) {
                return;
            }
            // A batch due before this step waited for room: it leaves now.
            let age = now - t.max(time);
            let first = out.len();
            nozzle_of.clear();
            let before = cumulative(self.batch, self.per_batch);
            let after = cumulative(self.batch + 1, self.per_batch);
            for (j, nz) in (0u64..).zip(&self.nozzles) {
                // Particle c of the whole run goes to nozzle c mod n, so each
                // nozzle gets its share of the rounding; it walks the pattern
                // cyclically so every disc point is used equally in the long run.
                let done = (before + n - 1 - j) / n;
                let count = (after + n - 1 - j) / n - done;
                for i in done..done + count {
                    let [a, b] = self.pattern[(i % points) as usize];
                    let [u1, u2] = self.law.draw(&mut self.rng, self.spread);
                    let v = add(
                        scale(nz.axis, self.speed),
                        add(scale(nz.e1, u1), scale(nz.e2, u2)),
                    );
                    let x = add(
                        nz.exit,
                        add(add(scale(nz.e1, a), scale(nz.e2, b)), scale(v, age)),
                    );
                    out.push((x, v));
                    nozzle_of.push(j as usize);
                }
            }
            if !place(&out[first..], &nozzle_of) {
                out.truncate(first);
                return;
            }
            self.batch += 1;
        }
    }

    /// Whether a batch is due in [time, time + dt): [`Emitter::emit`] would
    /// offer one.
    pub fn due(&self, time: Real, dt: Real) -> bool {
        let t = self.start_time + self.batch as Real * self.tau;
        t < time + dt && !self.end_time.is_some_and(|e| t >= e)
    }

    /// How far from its nozzle's exit a particle seeded in a step `dt` can
    /// lie: the disc's radius and the distance the fastest one travels.
    pub fn seed_reach(&self, dt: Real) -> Real {
        let disc = (self.pattern.iter())
            .map(|p| p[0].hypot(p[1]))
            .fold(0.0, Real::max);
        disc + self.speed_limit() * dt
    }

    /// This saved emitter's progress under the spread of `built`, the
    /// emitter the case in force builds (the law is not saved).
    pub fn with_spread_of(self, built: &Emitter) -> Self {
        Self {
            law: built.law,
            spread: built.spread,
            ..self
        }
    }

    /// The simulated momentum flow R m u (N), all nozzles together.
    pub fn momentum_flow(&self) -> Real {
        self.particle_rate() * self.mass * self.speed
    }

    /// Mean seeded particles per second, all nozzles together.
    pub fn particle_rate(&self) -> Real {
        self.per_batch / self.tau
    }

    /// Particles seeded so far.
    pub fn seeded(&self) -> u64 {
        cumulative(self.batch, self.per_batch)
    }

    /// Height of the nozzle exits (of the first nozzle for a tuyere).
    pub fn tip_z(&self) -> Real {
        self.nozzles[0].exit[2]
    }

    /// Speed of the seeded particles along the nozzle axis.
    pub fn exit_speed(&self) -> Real {
        self.speed
    }

    /// The fastest seeded particle: the transverse parts are orthogonal to the axis.
    pub fn speed_limit(&self) -> Real {
        let transverse = match self.law {
            SpreadLaw::Uniform => 2.0 * self.spread.powi(2),
            SpreadLaw::Gaussian => (GAUSSIAN_CUT * self.spread).powi(2),
        };
        (self.speed.powi(2) + transverse).sqrt()
    }

    /// The free jets of the nozzles, for a lance whose particles leave with
    /// the free jet's spread (none for a uniform spread, a tuyere's), their
    /// gas of rest density `rest_density`, over a bath at `bath_level`, the
    /// particles taking their inertia over the last `stretch` before it.
    pub fn free_jets(
        &self,
        rest_density: Real,
        bath_level: Option<Real>,
        stretch: Real,
    ) -> Vec<FreeJet> {
        if self.law != SpreadLaw::Gaussian {
            return Vec::new();
        }
        let per_nozzle = self.momentum_flow() / self.nozzles.len() as Real;
        let diameter = (4.0 * per_nozzle / (PI * rest_density * self.speed.powi(2))).sqrt();
        self.nozzles
            .iter()
            .map(|nz| {
                let reach = bath_level
                    .and_then(|level| nz.landing(level))
                    .map_or(Real::INFINITY, |l| l.path);
                FreeJet {
                    exit: nz.exit,
                    axis: nz.axis,
                    diameter,
                    reach,
                    landing: reach - stretch,
                }
            })
            .collect()
    }

    /// The gas phase the particles join.
    pub fn phase(&self) -> &str {
        &self.phase
    }

    /// The exits, lance nozzle k at angle 2 pi k / n.
    pub fn nozzles(&self) -> &[Nozzle] {
        &self.nozzles
    }

    /// Whether two different nozzles put seed points (the disc patterns on
    /// their exits) within `within` of each other.
    pub fn nozzles_seed_together(&self, within: Real) -> bool {
        let reach = (self.pattern.iter())
            .map(|p| p[0].hypot(p[1]))
            .fold(0.0, Real::max);
        let points = |nz: &Nozzle| -> Vec<[Real; 3]> {
            (self.pattern.iter())
                .map(|&[a, b]| add(nz.exit, add(scale(nz.e1, a), scale(nz.e2, b))))
                .collect()
        };
        let near = |p: [Real; 3], q: [Real; 3], r: Real| {
            let d = sub(p, q);
            dot(d, d) < r * r
        };
        let seeds: Vec<Vec<[Real; 3]>> = self.nozzles.iter().map(points).collect();
        (0..self.nozzles.len()).any(|k| {
            (k + 1..self.nozzles.len())
                .filter(|&j| {
                    near(
                        self.nozzles[k].exit,
                        self.nozzles[j].exit,
                        2.0 * reach + within,
                    )
                })
                .any(|j| (seeds[k].iter()).any(|&a| seeds[j].iter().any(|&b| near(a, b, within))))
        })
    }
}

/// How the transverse velocities are drawn.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
enum SpreadLaw {
    /// Uniform in [-spread, spread) on each axis.
    #[default]
    Uniform,
    /// Normal of standard deviation `spread` on each axis (the pair's
    /// radius cut at `GAUSSIAN_CUT` deviations, so the speed is bounded).
    Gaussian,
}

/// The Gaussian spread's cut, in standard deviations of the transverse
/// velocity's radius: exp(-8) = 0.03 % of the particles are drawn beyond it.
const GAUSSIAN_CUT: Real = 4.0;

impl SpreadLaw {
    /// The two transverse velocities of one particle.
    fn draw(self, rng: &mut Pcg64, spread: Real) -> [Real; 2] {
        match self {
            SpreadLaw::Uniform => [symmetric(rng, spread), symmetric(rng, spread)],
            SpreadLaw::Gaussian => {
                // Box-Muller: both normals of a pair from two uniforms.
                let u = 1.0 - unit(rng);
                let phi = 2.0 * PI * unit(rng);
                let r = spread * (-2.0 * u.ln()).sqrt().min(GAUSSIAN_CUT);
                let (s, c) = phi.sin_cos();
                [r * c, r * s]
            }
        }
    }
}

/// The angular standard deviation per transverse axis of a free round jet
/// of spreading rate `rate`. Its mean velocity is Gaussian in r with half
/// width r_half = rate x, so its momentum flux rho u^2 is Gaussian with
/// standard deviation r_half / (2 sqrt(ln 2)) per axis; particles that keep
/// their angle carry that flux out to the same width.
pub fn free_jet_angle(rate: Real) -> Real {
    rate / (2.0 * std::f64::consts::LN_2.sqrt())
}

/// floor(k q): particles in batches 0..k.
fn cumulative(k: u64, q: Real) -> u64 {
    (k as Real * q).floor() as u64
}

/// A square lattice of the gas spacing clipped to the disc, so that batches one
/// spacing apart seed one particle per spacing^3, the gas phase's own packing.
fn disc_pattern(diameter: Real, spacing: Real) -> Vec<[Real; 2]> {
    let r = 0.5 * diameter / spacing;
    let m = r.floor() as i64;
    let pts: Vec<[Real; 2]> = (-m..=m)
        .flat_map(|j| (-m..=m).map(move |i| [i as Real, j as Real]))
        // The tolerance keeps points that sit on the rim up to rounding.
        .filter(|p| p[0] * p[0] + p[1] * p[1] <= r * r + 1e-9)
        .map(|p| [p[0] * spacing, p[1] * spacing])
        .collect();
    let mut near: Vec<Real> = pts.iter().map(|p| p[0].hypot(p[1])).collect();
    let mut next = near
        .iter()
        .position(|&d| d == 0.0)
        .expect("the centre is a lattice point");
    let mut order = Vec::with_capacity(pts.len());
    loop {
        let c = pts[next];
        order.push(c);
        near[next] = Real::NEG_INFINITY;
        for (d, p) in near.iter_mut().zip(&pts) {
            *d = d.min((p[0] - c[0]).hypot(p[1] - c[1]));
        }
        // The first of equal distances wins, so the order is reproducible.
        let (i, far) = near
            .iter()
            .enumerate()
            .fold((0, Real::NEG_INFINITY), |best, (i, &d)| {
                if d > best.1 { (i, d) } else { best }
            });
        if far == Real::NEG_INFINITY {
            return order;
        }
        next = i;
    }
}

/// The generator of emitter `index`: Pcg64 streams that differ only in the
/// increment can be correlated, so the index also scrambles the state.
fn stream_rng(seed: u64, index: u64) -> Pcg64 {
    let hi = splitmix64(seed);
    let lo = splitmix64(hi ^ splitmix64(index));
    Pcg64::new((u128::from(hi) << 64) | u128::from(lo), u128::from(index))
}

fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Uniform in [0, 1): 53 random bits scaled, the same on every platform.
fn unit(rng: &mut Pcg64) -> Real {
    (rng.next_u64() >> 11) as Real / (1u64 << 53) as Real
}

/// Uniform in [-half, half).
fn symmetric(rng: &mut Pcg64, half: Real) -> Real {
    half * (2.0 * unit(rng) - 1.0)
}

fn describe((key, message): Invalid) -> String {
    format!("key `{}`: {message}", key.join("."))
}

#[cfg(test)]
mod tests;
