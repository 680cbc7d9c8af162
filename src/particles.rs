//! Particle storage: structure of arrays, one store per phase, one for walls.

use crate::Real;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Three coordinate arrays: the layout the neighbour loops vectorise over.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec3s {
    pub x: Vec<Real>,
    pub y: Vec<Real>,
    pub z: Vec<Real>,
}

impl Vec3s {
    pub fn zeros(n: usize) -> Self {
        Self {
            x: vec![0.0; n],
            y: vec![0.0; n],
            z: vec![0.0; n],
        }
    }
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    #[inline(always)]
    pub fn get(&self, i: usize) -> [Real; 3] {
        [self.x[i], self.y[i], self.z[i]]
    }
    #[inline(always)]
    pub fn set(&mut self, i: usize, v: [Real; 3]) {
        self.x[i] = v[0];
        self.y[i] = v[1];
        self.z[i] = v[2];
    }
    pub fn push(&mut self, v: [Real; 3]) {
        self.x.push(v[0]);
        self.y.push(v[1]);
        self.z.push(v[2]);
    }
    /// Reorders so that new slot k holds old element order[k].
    pub fn permute(&mut self, order: &[u32], scratch: &mut Vec<Real>) {
        for v in [&mut self.x, &mut self.y, &mut self.z] {
            permute(v, order, scratch);
        }
    }
    /// Keeps the elements whose flag is true, in order.
    pub fn retain(&mut self, keep: &[bool]) {
        for v in [&mut self.x, &mut self.y, &mut self.z] {
            retain(v, keep);
        }
    }
    /// Multiplies every vector by `factor`.
    pub fn scale(&mut self, factor: Real) {
        for v in [&mut self.x, &mut self.y, &mut self.z] {
            v.iter_mut().for_each(|c| *c *= factor);
        }
    }
}

pub fn permute<T: Copy>(v: &mut Vec<T>, order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(order.iter().map(|&o| v[o as usize]));
    std::mem::swap(v, scratch);
}

pub fn retain<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        keep[k - 1]
    });
}

/// The moving state of one fluid phase: positions, velocities and (wcsph)
/// density are integrated; the rest is recomputed every step.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseParticles {
    pub pos: Vec3s,
    pub vel: Vec3s,
    pub acc: Vec<[Real; 3]>,
    pub density: Vec<Real>,
    /// d rho / dt from the continuity equation (wcsph).
    pub drho: Vec<Real>,
    pub pressure: Vec<Real>,
    /// 1 / density and pressure / density^2, for the pair loops.
    pub inv_density: Vec<Real>,
    pub pressure_term: Vec<Real>,
    /// Colour-field normal (wcsph), pointing into the fluid.
    pub normal: Vec<[Real; 3]>,
    /// The surface's mean curvature at an outermost particle times the area
    /// of surface it stands for, kappa a (wcsph with surface tension; NaN
    /// elsewhere), for the force pass.
    pub curvature_area: Vec<Real>,
    /// 1 where the colour-field normal exceeds the surface threshold.
    pub surface: Vec<u8>,
    /// Inertial mass over the particle's own mass: 1, or more for a jet
    /// particle that stands for the ambient gas its free jet has entrained
    /// (`crate::physics::entrainment`). Every force accelerates it by
    /// F / (m inertia); its density and weight stay its own.
    pub inertia: Vec<Real>,
    /// The liquid a gas particle drags along, over its own mass (set by the
    /// buoyancy pass, `crate::physics::buoyancy`): its inertia is
    /// m (inertia + added_mass) for every force, the DEM contact too.
    pub added_mass: Vec<Real>,
    /// The passive tracer each particle carries (`case::TracerCfg`); None
    /// where the case gives this phase none.
    pub tracer: Option<Vec<Real>>,
}

impl PhaseParticles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
    pub fn push(&mut self, p: [Real; 3], v: [Real; 3]) {
        self.pos.push(p);
        self.vel.push(v);
        self.inertia.push(1.0);
        self.added_mass.push(0.0);
        if let Some(t) = &mut self.tracer {
            t.push(0.0);
        }
    }
    /// Calls `f(i, position, velocity, acceleration)` for every particle, in
    /// parallel; the position and velocity written back.
    pub fn for_each_state(
        &mut self,
        f: impl Fn(usize, &mut [Real; 3], &mut [Real; 3], [Real; 3]) + Sync,
    ) {
        let (p, v) = (&mut self.pos, &mut self.vel);
        p.x.par_iter_mut()
            .zip(p.y.par_iter_mut())
            .zip(p.z.par_iter_mut())
            .zip(v.x.par_iter_mut())
            .zip(v.y.par_iter_mut())
            .zip(v.z.par_iter_mut())
            .zip(self.acc.par_iter())
            .enumerate()
            .with_min_len(4096)
            .for_each(|(i, ((((((px, py), pz), vx), vy), vz), a))| {
                let mut pos = [*px, *py, *pz];
                let mut vel = [*vx, *vy, *vz];
                f(i, &mut pos, &mut vel, *a);
                [*px, *py, *pz] = pos;
                [*vx, *vy, *vz] = vel;
            });
    }

    /// Sizes the derived arrays to the particle count; `continuity` (the
    /// wcsph scheme) also those of the continuity pass, `drho` and
    /// `normal`, which the thesis scheme leaves empty (32 bytes a particle).
    pub fn fit_derived(&mut self, continuity: bool) {
        let n = self.len();
        self.acc.resize(n, [0.0; 3]);
        self.density.resize(n, 0.0);
        self.pressure.resize(n, 0.0);
        self.inv_density.resize(n, 0.0);
        self.pressure_term.resize(n, 0.0);
        self.surface.resize(n, 0);
        let m = if continuity { n } else { 0 };
        self.drho.resize(m, 0.0);
        self.normal.resize(m, [0.0; 3]);
        self.curvature_area.resize(m, Real::NAN);
    }
    pub fn retain(&mut self, keep: &[bool]) {
        self.pos.retain(keep);
        self.vel.retain(keep);
        retain(&mut self.acc, keep);
        retain(&mut self.density, keep);
        retain(&mut self.drho, keep);
        retain(&mut self.pressure, keep);
        retain(&mut self.inv_density, keep);
        retain(&mut self.pressure_term, keep);
        retain(&mut self.surface, keep);
        retain(&mut self.normal, keep);
        retain(&mut self.curvature_area, keep);
        retain(&mut self.inertia, keep);
        retain(&mut self.added_mass, keep);
        if let Some(t) = &mut self.tracer {
            retain(t, keep);
        }
    }
}

/// The elements `idx` of `v` (an array sized to `n` particles; an empty
/// one, the arrays a scheme leaves out, stays empty).
fn pick<T: Copy>(v: &[T], idx: &[u32], n: usize) -> Vec<T> {
    if v.len() == n {
        idx.iter().map(|&i| v[i as usize]).collect()
    } else {
        Vec::new()
    }
}

/// Writes `from`'s elements into `v` at `idx` (where `v` is not left out).
fn put<T: Copy>(v: &mut [T], idx: &[u32], from: &[T]) {
    if !from.is_empty() {
        for (&i, &x) in idx.iter().zip(from) {
            v[i as usize] = x;
        }
    }
}

impl Vec3s {
    fn pick(&self, idx: &[u32]) -> Self {
        let n = self.len();
        Self {
            x: pick(&self.x, idx, n),
            y: pick(&self.y, idx, n),
            z: pick(&self.z, idx, n),
        }
    }
    fn put(&mut self, idx: &[u32], from: &Self) {
        put(&mut self.x, idx, &from.x);
        put(&mut self.y, idx, &from.y);
        put(&mut self.z, idx, &from.z);
    }
    fn append(&mut self, other: &Self) {
        self.x.extend_from_slice(&other.x);
        self.y.extend_from_slice(&other.y);
        self.z.extend_from_slice(&other.z);
    }
}

/// Which arrays a copy of particles carries between the ranks of a run
/// (`crate::world`'s partition).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Carry {
    /// Every array: the snapshots.
    Whole,
    /// What a step carries over (the arrays the neighbour search keeps in
    /// order): a particle changing rank, a halo copy before the search. The
    /// derived arrays are recomputed before anything reads them.
    State,
    /// What the density pass changed and the force pass reads of a
    /// neighbour: a halo copy's refresh.
    Pressure,
}

impl PhaseParticles {
    /// The particles `idx`, in that order, with the arrays `carry` names
    /// (the others empty).
    pub fn select(&self, idx: &[u32], carry: Carry) -> Self {
        let n = self.len();
        let (state, pressure) = match carry {
            Carry::Whole => (true, true),
            Carry::State => (true, false),
            Carry::Pressure => (false, true),
        };
        let whole = carry == Carry::Whole;
        let take = |v: &[Real], on: bool| if on { pick(v, idx, n) } else { Vec::new() };
        Self {
            pos: if state {
                self.pos.pick(idx)
            } else {
                Vec3s::default()
            },
            vel: if state {
                self.vel.pick(idx)
            } else {
                Vec3s::default()
            },
            acc: if whole {
                pick(&self.acc, idx, n)
            } else {
                Vec::new()
            },
            density: take(&self.density, true),
            drho: take(&self.drho, whole),
            pressure: take(&self.pressure, pressure),
            inv_density: take(&self.inv_density, true),
            pressure_term: take(&self.pressure_term, pressure),
            normal: if pressure {
                pick(&self.normal, idx, n)
            } else {
                Vec::new()
            },
            curvature_area: if pressure {
                pick(&self.curvature_area, idx, n)
            } else {
                Vec::new()
            },
            surface: if whole {
                pick(&self.surface, idx, n)
            } else {
                Vec::new()
            },
            inertia: take(&self.inertia, state),
            added_mass: take(&self.added_mass, state),
            tracer: (self.tracer.as_ref()).map(|t| take(t, state)),
        }
    }

    /// Gives back the room of particles no longer held.
    pub fn shrink_to_fit(&mut self) {
        for v in [&mut self.pos, &mut self.vel] {
            for c in [&mut v.x, &mut v.y, &mut v.z] {
                c.shrink_to_fit();
            }
        }
        self.acc.shrink_to_fit();
        self.normal.shrink_to_fit();
        self.curvature_area.shrink_to_fit();
        self.surface.shrink_to_fit();
        for v in [
            &mut self.density,
            &mut self.drho,
            &mut self.pressure,
            &mut self.inv_density,
            &mut self.pressure_term,
            &mut self.inertia,
            &mut self.added_mass,
        ] {
            v.shrink_to_fit();
        }
        if let Some(t) = &mut self.tracer {
            t.shrink_to_fit();
        }
    }

    /// Overwrites the particles `idx` with `from`'s (as many, in order).
    pub fn overwrite(&mut self, idx: &[u32], from: &Self) {
        // The density travels with every carry.
        assert_eq!(idx.len(), from.density.len(), "one particle per slot");
        self.pos.put(idx, &from.pos);
        self.vel.put(idx, &from.vel);
        put(&mut self.acc, idx, &from.acc);
        put(&mut self.density, idx, &from.density);
        put(&mut self.drho, idx, &from.drho);
        put(&mut self.pressure, idx, &from.pressure);
        put(&mut self.inv_density, idx, &from.inv_density);
        put(&mut self.pressure_term, idx, &from.pressure_term);
        put(&mut self.normal, idx, &from.normal);
        put(&mut self.curvature_area, idx, &from.curvature_area);
        put(&mut self.surface, idx, &from.surface);
        put(&mut self.inertia, idx, &from.inertia);
        put(&mut self.added_mass, idx, &from.added_mass);
        if let (Some(t), Some(from)) = (&mut self.tracer, &from.tracer) {
            put(t, idx, from);
        }
    }

    /// Appends `other`'s particles, array by array (an array `other`
    /// leaves out leaves this one short: the search's `fit_derived` sizes
    /// the derived arrays again).
    pub fn append(&mut self, other: &Self) {
        self.pos.append(&other.pos);
        self.vel.append(&other.vel);
        self.acc.extend_from_slice(&other.acc);
        self.density.extend_from_slice(&other.density);
        self.drho.extend_from_slice(&other.drho);
        self.pressure.extend_from_slice(&other.pressure);
        self.inv_density.extend_from_slice(&other.inv_density);
        self.pressure_term.extend_from_slice(&other.pressure_term);
        self.normal.extend_from_slice(&other.normal);
        self.curvature_area.extend_from_slice(&other.curvature_area);
        self.surface.extend_from_slice(&other.surface);
        self.inertia.extend_from_slice(&other.inertia);
        self.added_mass.extend_from_slice(&other.added_mass);
        if let (Some(t), Some(other)) = (&mut self.tracer, &other.tracer) {
            t.extend_from_slice(other);
        }
    }
}

/// Wall particles: fixed unless moved, they enter density sums and pressure.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BoundaryParticles {
    pub pos: Vec3s,
    pub vel: Vec3s,
}

impl BoundaryParticles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
