//! The tracer's measures (issue 15, item 4): what a probe reads, the
//! bath's mean and spread, and the mixing time as water-model experiments
//! take it from their probes' records.

use crate::Real;
use crate::particles::PhaseParticles;
use crate::physics::kernels::Poly6;

/// A probe's reading at `point`: the Shepard (normalised) kernel average
/// Σ W_j c_j / Σ W_j of the tracer over the particles within h, the
/// volume a conductivity probe averages over. The particles of one phase
/// have equal masses and nearly equal densities, so the mass weights of a
/// kernel estimate cancel. None where no particle lies within h (a probe
/// the bath has left) or the phase carries no tracer.
pub fn probe(f: &PhaseParticles, point: [Real; 3], h: Real) -> Option<Real> {
    let tracer = f.tracer.as_ref()?;
    let kernel = Poly6::new(h);
    let (mut weight, mut sum) = (0.0, 0.0);
    for (i, &c) in tracer.iter().enumerate() {
        let p = f.pos.get(i);
        let r2 = (0..3).map(|a| (p[a] - point[a]).powi(2)).sum::<Real>();
        if r2 < h * h {
            let w = kernel.w(r2);
            weight += w;
            sum += w * c;
        }
    }
    (weight > 0.0).then(|| sum / weight)
}

/// The tracer's mean over the phase's particles (equal masses: the value
/// the fully mixed bath takes) and its coefficient of variation, the
/// standard deviation over the mean (the bath-wide spread; 0 when mixed).
/// None for a phase without particles or tracer.
pub fn spread(f: &PhaseParticles) -> Option<(Real, Real)> {
    let t = f.tracer.as_ref().filter(|t| !t.is_empty())?;
    let n = t.len() as Real;
    let mean = t.iter().sum::<Real>() / n;
    let var = t.iter().map(|c| (c - mean).powi(2)).sum::<Real>() / n;
    Some((mean, var.sqrt() / mean.abs()))
}

/// The mixing time of sampled records: the first sample time from which
/// every record stays within `band` (relative) of its reference, that is
/// the time of the sample after the last one outside (the resolution is
/// the sampling interval). `samples` holds (time, reference, readings);
/// a missing reading counts as outside. None when the last sample is
/// outside: not mixed by the end.
pub fn mixing_time(samples: &[(Real, Real, Vec<Option<Real>>)], band: Real) -> Option<Real> {
    let inside = |(_, reference, readings): &(Real, Real, Vec<Option<Real>>)| {
        readings
            .iter()
            .all(|r| r.is_some_and(|c| (c - reference).abs() <= band * reference.abs()))
    };
    let first_inside = match samples.iter().rposition(|s| !inside(s)) {
        Some(last_out) => last_out + 1,
        None => 0,
    };
    samples.get(first_inside).map(|s| s.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice(n: i32, dx: Real, tracer: impl Fn([Real; 3]) -> Real) -> PhaseParticles {
        let mut f = PhaseParticles {
            tracer: Some(Vec::new()),
            ..Default::default()
        };
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    f.push([i, j, k].map(|v| v as Real * dx), [0.0; 3]);
                }
            }
        }
        let values: Vec<Real> = (0..f.len()).map(|i| tracer(f.pos.get(i))).collect();
        f.tracer = Some(values);
        f
    }

    /// A uniform tracer reads its value anywhere inside; a linear one its
    /// value at the probe where the neighbourhood is symmetric; outside the
    /// bath a probe reads nothing.
    #[test]
    fn a_probe_reads_the_kernel_average_of_the_tracer() {
        let (dx, h) = (0.01, 0.025);
        let uniform = lattice(10, dx, |_| 0.7);
        let c = probe(&uniform, [0.043, 0.051, 0.038], h).unwrap();
        assert!((c - 0.7).abs() < 1e-12, "{c}");
        let linear = lattice(10, dx, |p| 2.0 + 30.0 * p[2]);
        let c = probe(&linear, [0.05, 0.05, 0.05], h).unwrap();
        assert!((c - 3.5).abs() < 1e-12, "{c}");
        assert_eq!(probe(&uniform, [0.5, 0.5, 0.5], h), None);
        assert_eq!(probe(&PhaseParticles::default(), [0.0; 3], h), None);
    }

    #[test]
    fn the_spread_is_the_coefficient_of_variation() {
        // Half the particles at 1, half at 0: mean 1/2, deviation 1/2.
        let f = lattice(4, 0.01, |p| if p[0] < 0.015 { 1.0 } else { 0.0 });
        let (mean, cov) = spread(&f).unwrap();
        assert!((mean - 0.5).abs() < 1e-15 && (cov - 1.0).abs() < 1e-15);
        let mixed = lattice(4, 0.01, |_| 0.5);
        assert_eq!(spread(&mixed), Some((0.5, 0.0)));
    }

    /// The mixing time is the sample after the last excursion beyond the
    /// band, not the first entry into it.
    #[test]
    fn the_mixing_time_waits_for_the_last_excursion() {
        let s = |t: Real, readings: &[Real]| (t, 1.0, readings.iter().map(|&c| Some(c)).collect());
        let samples = vec![
            s(0.0, &[0.0, 3.0]),
            s(1.0, &[0.97, 1.02]),
            s(2.0, &[1.06, 1.0]),
            s(3.0, &[0.99, 1.04]),
            s(4.0, &[1.0, 1.01]),
        ];
        assert_eq!(mixing_time(&samples, 0.05), Some(3.0));
        assert_eq!(mixing_time(&samples, 0.1), Some(1.0));
        assert_eq!(mixing_time(&samples[..3], 0.05), None);
        let mut gone = samples.clone();
        gone[3].2[0] = None;
        assert_eq!(mixing_time(&gone, 0.05), Some(4.0));
    }
}
