//! The method's numerical constants: every number that is neither a
//! property of the case nor part of a formula's definition, with its
//! default and where it comes from. One struct, after rapier's
//! `IntegrationParameters`; the set-up and the passes read it.

use crate::Real;

/// The numerical constants of the method. `Numerics::default()` is what
/// every case runs with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    /// Lowest continuity density (wcsph), as a fraction of the rest density:
    /// streams crossing each other (a gas jet through its own rebound) can
    /// drive it to zero and below; the floor keeps 1/rho finite, as
    /// DualSPHysics' `RhopOutMin` does. Default 0.5.
    pub density_floor: Real,
    /// The added mass of a gas particle among liquid, as a fraction of the
    /// liquid its cell displaces (`physics::buoyancy`): 1/2, a sphere's
    /// (Lamb 1932, Hydrodynamics, art. 92). Default 0.5.
    pub added_mass_coefficient: Real,
    /// The drag coefficient of a dispersed bubble (`physics::drag`): 8/3,
    /// the spherical-cap bubble's, with which its terminal speed is Davies
    /// & Taylor's (1950) 0.71 sqrt(g d) (Clift, Grace & Weber 1978, Bubbles,
    /// Drops and Particles, ch. 8: bubbles of d above about 5 mm in water,
    /// Eotvos number above 40, tend to it). Default 8/3.
    pub bubble_drag_coefficient: Real,
    /// The Smagorinsky constant C_s of the tracer's eddy diffusivity
    /// (`physics::tracer`), the filter width being the phase's spacing:
    /// 0.12, DualSPHysics' sub-particle-scale turbulence model's (Dalrymple
    /// & Rogers 2006, Coastal Engineering 53: 141). Default 0.12.
    pub smagorinsky_constant: Real,
    /// The turbulent Schmidt number Sc_t = nu_t / D_t of the tracer: 0.7,
    /// the value commonly taken for jets and plumes (Tominaga & Stathopoulos
    /// 2007, Atmospheric Environment 41: 8091, a review: 0.2-1.3, 0.7 most
    /// often). Default 0.7.
    pub turbulent_schmidt: Real,
    /// The last stretch of a lance jet before the still bath, in kernel
    /// radii h, over which its particles take the free jet's entrained
    /// inertia (`physics::entrainment`): one h, the reach of the bath's
    /// particles, taken before any run. Default 1.
    pub entrainment_stretch: Real,
    /// Cap of d_B / d_A in the no-slip wall velocity (Morris, Fox & Zhu
    /// 1997 cap beta = 1 + d_B / d_A at 1.5, which leaves the Poiseuille
    /// case 6.7 % fast; measured: +3.4 % at this cap). Default 1.
    pub no_slip_ratio_cap: Real,
    /// How much closer than at rest to the nearest wall particle a particle
    /// comes before the wall-normal force acts, in spacings: a quarter for
    /// gas and for liquids (the force then starts a quarter spacing above
    /// the wall face, where a resting column's bottom layer never comes:
    /// the hydrostatic tank is unchanged at 2.68 % L2). With the depth read
    /// from the walls' centroid the liquids took half, as a smaller slack
    /// disturbed a resting column; read from the nearest wall particle, half
    /// let a k = 12 fill collapsing onto a box floor lose 108 of 1,200
    /// particles through it in 0.5 s, a quarter 4 (`tests/settling.rs`'s
    /// tank without the stage; 52 with the centroid).
    pub wall_normal_slack_gas: Real,
    pub wall_normal_slack_liquid: Real,
    /// The wall contact stiffness stops the deepest hydrostatic load: a
    /// column the domain's height presses into the wall by under 1 / this
    /// of a spacing (rho0 g H x this / spacing). Default 10.
    pub wall_load_factor: Real,
    /// ... and, for a phase a source seeds, its fastest particle within a
    /// fraction of a spacing (rho0 v^2 x this / spacing): gas rebounding
    /// from the bath at jet speed otherwise passes through the walls.
    /// Default 20, tested up to 30 m/s.
    pub wall_impact_factor: Real,
    /// Behind the first wall layer, this many wall spacings behind the
    /// inner face, a particle has leaked (the first layer's centre is half
    /// a spacing behind it). Default 0.5.
    pub leak_depth: Real,
    /// eta^2 / h_s^2 of the viscous terms' 1 / (r^2 + eta^2) guard
    /// (Monaghan 1992: eta = 0.1 h). Default 0.01.
    pub viscous_guard: Real,
    /// Default colour-field threshold (1/m, times h) above which a
    /// particle is on the surface: the thesis scheme flags only the outer
    /// layer (its 10 at h = 0.05), the curvature CSF of wcsph needs the
    /// normals of the whole surface band. Defaults 0.5 and 0.25.
    pub surface_threshold_thesis: Real,
    pub surface_threshold_wcsph: Real,
    /// The curvature CSF (wcsph): a surface particle is outermost when no
    /// particle of its phase lies more than `outermost_depth` spacings
    /// further out along its normal within `outermost_width` spacings of it
    /// sideways (the next layer of a lattice lies a spacing in, its
    /// diagonal neighbour 1.41 spacings aside). Defaults 0.5 and 1.5.
    pub outermost_depth: Real,
    pub outermost_width: Real,
    /// The curvature fitted through the outermost particles is bounded by
    /// this over h (a sphere of radius h / 2). Without a bound a cube's
    /// corners are flung off; at 1 / h (until stop 39) the bound held the
    /// tips of a lattice sphere of 8 spacings too weakly, and they left as
    /// jets (docs/validation.md, "The CSF's work"). Default 2.
    pub curvature_bound: Real,
    /// A particle faster than this many times the largest of the sound
    /// speeds and sqrt(2 |g| domain height) stops the run as unstable
    /// (unless `simulation.max_speed` says otherwise). Default 10.
    pub max_speed_factor: Real,
    /// A step that deletes more than this fraction of a phase, and more
    /// than `loss_min` particles, stops the run as unstable: a flow leaves
    /// the domain gradually, an explosion throws particles out between two
    /// checks. Defaults 0.1 and 100.
    pub loss_fraction: f64,
    pub loss_min: u64,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            density_floor: 0.5,
            added_mass_coefficient: 0.5,
            bubble_drag_coefficient: 8.0 / 3.0,
            smagorinsky_constant: 0.12,
            turbulent_schmidt: 0.7,
            entrainment_stretch: 1.0,
            no_slip_ratio_cap: 1.0,
            wall_normal_slack_gas: 0.25,
            wall_normal_slack_liquid: 0.25,
            wall_load_factor: 10.0,
            wall_impact_factor: 20.0,
            leak_depth: 0.5,
            viscous_guard: 0.01,
            surface_threshold_thesis: 0.5,
            surface_threshold_wcsph: 0.25,
            outermost_depth: 0.5,
            outermost_width: 1.5,
            curvature_bound: 2.0,
            max_speed_factor: 10.0,
            loss_fraction: 0.1,
            loss_min: 100,
        }
    }
}
