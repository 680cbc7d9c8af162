pub const HYDROSTATIC_L2: f64 = 0.03;
pub const HYDROSTATIC_DENSITY: f64 = 0.01;
pub const DAM_BREAK_FRONT: f64 = 0.10;
pub const DROPLET_RADIUS: f64 = 0.10;
pub const DROPLET_START: f64 = 1.15;
/// The mode-2 period against Rayleigh's: issue 16's 5 % (10 % until the
/// validation drop entered the curvature CSF's measured range, stop 38).
pub const RAYLEIGH_PERIOD: f64 = 0.05;
/// The oscillating drop's swing over its second Rayleigh period against
/// its first, less Lamb's viscous decay (absolute).
pub const VISCOUS_DECAY: f64 = 0.05;
pub const MOMENTUM: f64 = 1e-12;
/// |e_sphdem - e_model| for the restitution against the finely
/// integrated contact law.
pub const RESTITUTION: f64 = 0.03;
pub const POISEUILLE: f64 = 0.05;
/// Density-ratio ladder: largest interface drift, in spacings.
pub const LADDER_DRIFT: f64 = 1.0;
/// Spurious speeds below sqrt(2 g dx LADDER_HOP): kinetic energy that
/// lifts a particle less than LADDER_HOP spacings.
pub const LADDER_HOP: f64 = 1.0;
/// Jet cavity: the mean depth may lie this fraction outside the
/// Banks-Chandrasekhara band (K = 6.4 to 7.8) on either edge.
pub const CAVITY_BAND: f64 = 0.25;
/// Jet cavity: the oscillation frequency of published water models (Hz).
pub const CAVITY_FREQUENCY: (f64, f64) = (3.0, 16.0);
/// Free jet: the momentum flow through a plane against the emitted one.
pub const FREE_JET_MOMENTUM: f64 = 0.05;
/// Free jet: the half-width and the centre-line velocity against the
/// self-similar round jet.
pub const FREE_JET_PROFILE: f64 = 0.15;
/// Real lance: each jet's depth may lie this fraction outside its own
/// Banks-Chandrasekhara band (issue 14: jets of a lance scatter more).
pub const LANCE_BAND: f64 = 0.35;
/// A tuyere's delivery against its configured mass rate over a second of
/// blowing (issue 15 item 3).
pub const TUYERE_DELIVERY: f64 = 0.05;
/// Mixing time: the band of the 95 % mixing time, the factor a mixing
/// time may lie off the water-model correlation (issue 15), and the range
/// of its exponent of the gas flow.
pub const MIXING_BAND: f64 = 0.05;
pub const MIXING_FACTOR: f64 = 2.0;
pub const MIXING_EXPONENT: (f64, f64) = (-0.6, -0.25);
