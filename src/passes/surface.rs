//! The surface pass of the curvature CSF (wcsph): which surface particles
//! are outermost, then the curvature of the surface through each of them
//! and the area each stands for (`crate::physics::surface`). The force
//! pass reads it; only the outermost particles feel the CSF.

use super::ParticleSets;
use crate::Real;
use crate::physics::pair::PairTerms;
use crate::physics::surface::{Cap, SurfaceFit, unit_normal};
use rayon::prelude::*;

/// Whether each particle of phase `a` is outermost (a unit normal and an
/// empty cap outside it, `depth` and `width` in spacings); halo copies are
/// left to their owners.
pub fn outermost_pass(src: &ParticleSets, a: usize, depth: Real, width: Real, out: &mut [bool]) {
    let me = &src.fluid[a];
    let props = &src.phases[a];
    let (depth, width) = (depth * props.spacing(), width * props.spacing());
    for_each_owned(src, a, out, |i, flag| {
        *flag = unit_normal(me.normal[i], props.surface_threshold).is_some_and(|inward| {
            let mut cap = Cap::new(inward, depth, width);
            let cell = src.cells[a].coords(src.grid, i);
            src.gather(cell, me.pos.get(i), &me.pos, &src.cells[a], |_, d, r2| {
                cap.add(d, r2)
            });
            cap.outermost()
        });
    });
}

/// kappa a at each outermost particle of phase `a` (`outermost`, the
/// copies' flags from their owners): the surface's curvature from the fit
/// through its outermost neighbours, within +-`bound`, times the area it
/// stands for (`SurfaceFit::curvature_area`); NaN elsewhere or where the
/// fit has too few of them.
pub fn curvature_pass<M: PairTerms>(
    model: &M,
    src: &ParticleSets,
    a: usize,
    outermost: &[bool],
    bound: Real,
    out: &mut [Real],
) {
    let me = &src.fluid[a];
    let props = &src.phases[a];
    let spacing = props.spacing();
    for_each_owned(src, a, out, |i, kappa| {
        *kappa = Real::NAN;
        if !outermost[i] {
            return;
        }
        let Some(inward) = unit_normal(me.normal[i], props.surface_threshold) else {
            return;
        };
        let mut fit = SurfaceFit::new(inward, src.h);
        let cell = src.cells[a].coords(src.grid, i);
        src.gather(cell, me.pos.get(i), &me.pos, &src.cells[a], |j, d, r2| {
            if j != i && outermost[j] {
                fit.add(model.density_w(r2), d);
            }
        });
        if let Some(k) = fit.curvature_area(spacing, bound) {
            *kappa = k;
        }
    });
}

/// `f(i, out[i])` for each particle of phase `a` it owns, in parallel;
/// the halo's copies are left to their owners.
fn for_each_owned<T: Send>(
    src: &ParticleSets,
    a: usize,
    out: &mut [T],
    f: impl Fn(usize, &mut T) + Sync + Send,
) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, v)| {
            if !src.is_copy(a, i) {
                f(i, v)
            }
        });
}
