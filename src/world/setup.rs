//! Building the world from a case: each phase's constants (the wall
//! calibration among them), the particles of the blocks, fills and CSV
//! rows in hydrostatic balance, the walls, the sources.

use super::{Setup, State, Workspace, World};
use crate::Real;
use crate::case::{Case, PairModel, PhaseCfg, PhaseKind};
use crate::geometry;
use crate::interaction::Interactions;
use crate::measures;
use crate::mixing;
use crate::neighbors::{CellList, Grid};
use crate::particles::{BoundaryParticles, PhaseParticles, Vec3s};
use crate::physics::contact::{Contact, ContactLaws};
use crate::physics::drag::detached_bubble_diameter;
use crate::physics::eos::Eos;
use crate::physics::interface::completion_mass;
use crate::physics::numerics::Numerics;
use crate::physics::pair::PairTerms;
use crate::physics::phase::PhaseProps;
use crate::physics::wall::WallProps;
use crate::sources::Emitter;
use crate::vessel::Vessel;

/// What the set-up takes from the time-step scheme.
pub struct Discretisation<'a> {
    /// The scheme's pair terms: their density kernel is the wall
    /// calibration's.
    pub pairs: &'a dyn PairTerms,
    /// Divide the density sums by a perfect lattice's, so that a lattice
    /// is at rest (wcsph), or sum the raw kernel (the thesis).
    pub normalise_density: bool,
    /// The default surface threshold, times h.
    pub surface_threshold: Real,
    /// Particles carry the continuity arrays (drho and the colour normal).
    pub continuity: bool,
    /// The liquids' hydrostatic pressure is applied exactly
    /// (`physics::hydrostatic`), where gravity points along -z.
    pub hydrostatic_split: bool,
}

impl World {
    /// The world at t = 0, or the reason the case cannot be realised (a
    /// lance that does not fit its nozzles). The forces are not evaluated:
    /// the scheme does that.
    pub fn build(case: Case, disc: &Discretisation, numerics: Numerics) -> Result<Self, String> {
        let h = case.kernel.h;
        let periodic = [0, 1, 2].map(|a| case.domain.is_periodic(a));
        let grid = Grid::new(case.domain.min, case.domain.max, h, periodic);
        let min_spacing = case
            .phases
            .iter()
            .map(|p| p.spacing)
            .fold(Real::INFINITY, Real::min);
        let wall_spacing = case.boundary.spacing.unwrap_or(min_spacing);
        let mut props: Vec<PhaseProps> = case
            .phases
            .iter()
            .map(|p| phase_props(&case, p, disc, &numerics, wall_spacing))
            .collect();
        let vessel = Vessel::of(&case);
        let fluid = initial_particles(&case, &props, &vessel, disc.continuity);
        let (boundary, wall_cells, wall_reference) =
            walls(&case, &vessel, &grid, wall_spacing, periodic);
        let n = case.phases.len();
        let interactions = Interactions::of(&case);
        for (a, partners) in interactions.completion.iter().enumerate() {
            props[a].completion = partners
                .iter()
                .map(|&b| {
                    let gap = 2.0 * case.dem.radius_factor * h;
                    let (dx_a, dx_b) = (case.phases[a].spacing, case.phases[b].spacing);
                    let w = |r2: Real| disc.pairs.density_w(r2);
                    (b, completion_mass(props[a].mass, dx_a, dx_b, gap, h, w))
                })
                .collect();
        }
        let contact = interactions
            .any_dem()
            .then(|| contact_laws(&case, &interactions, &props, h));
        let c_max = props
            .iter()
            .map(|p| p.eos.sound_speed())
            .fold(0.0, Real::max);
        let height = case.domain.max[2] - case.domain.min[2];
        let max_speed = case.simulation.max_speed.unwrap_or(
            numerics.max_speed_factor
                * c_max.max((2.0 * case.simulation.gravity_norm() * height).sqrt()),
        );
        let state = State {
            time: 0.0,
            step: 0,
            dt: 0.0,
            fluid,
            boundary,
            wall_reference,
            deleted: vec![0; n],
            leaked: vec![0; n],
            unexpected: vec![0; n],
            seeded: vec![0; n],
            initial: Vec::new(),
            emitters: Vec::new(),
            bath_phase: None,
            bath_level: None,
            level_time: None,
            dem_substeps: 0,
            pair_count: 0,
        };
        let work = Workspace {
            cells: vec![CellList::default(); n],
            wall_cells,
            lost: vec![(0, [0.0; 3]); n],
            last_unexpected: vec![[0.0; 3]; n],
            need_colour: true,
            ..Workspace::default()
        };
        let setup = Setup {
            props,
            interactions,
            grid,
            contact,
            numerics,
            hs: 0.5 * h,
            max_speed,
            leak_depth: numerics.leak_depth * wall_spacing,
            vessel,
            continuity: disc.continuity,
        };
        let mut world = World {
            case,
            setup,
            state,
            work,
            timers: Default::default(),
            partition: None,
        };
        // The CSV rows now live in the particle arrays: a restarted bath is
        // not held twice.
        for init in &mut world.case.initial {
            init.rows = Vec::new();
        }
        world.delete_outside();
        world.refuse_start_losses()?;
        world.start_tracers()?;
        world.start_sources()?;
        Ok(world)
    }

    /// Blocks, fills and rows outside the domain or through the vessel's
    /// walls would be deleted at step 0, silently changing the case (a
    /// barrel radius of 3 m in a 0.76 m domain lost 223,520 particles, issue
    /// 17): an error naming the phase, the count and the first position.
    fn refuse_start_losses(&self) -> Result<(), String> {
        for (a, &gone) in self.state.deleted.iter().enumerate() {
            if gone > 0 {
                let p = self.work.lost[a].1;
                return Err(format!(
                    "{gone} particles of `{}` start outside the domain or beyond the vessel's walls (the first at ({:.4}, {:.4}, {:.4}) m) and would be deleted at step 0: move the blocks, fills or [[initial]] rows inside, or widen the domain",
                    self.case.phases[a].name, p[0], p[1], p[2]
                ));
            }
        }
        Ok(())
    }

    /// The tracer values of the `[[tracer]]` boxes that enter at the start;
    /// an error for a box that holds no particle of its phase, or a probe
    /// with no particle of the probed phase within h (it would read
    /// nothing).
    fn start_tracers(&mut self) -> Result<(), String> {
        for (a, phase) in self.case.phases.iter().enumerate() {
            if self.case.carries_tracer(&phase.name) {
                self.state.fluid[a].tracer = Some(vec![0.0; self.state.fluid[a].len()]);
            }
        }
        for (k, t) in self.case.tracers.iter().enumerate() {
            let a = self.case.phase_index(&t.phase).expect("checked phase name");
            let f = &self.state.fluid[a];
            if !(0..f.len()).any(|i| t.contains(f.pos.get(i))) {
                return Err(format!(
                    "tracer.{k}: the box ({}, {}, {}) .. ({}, {}, {}) holds no particle of `{}` at the start: move it into the bath",
                    t.min[0], t.min[1], t.min[2], t.max[0], t.max[1], t.max[2], t.phase
                ));
            }
        }
        self.add_tracer_pulses(f64::NEG_INFINITY, 0.0);
        if let Some(m) = &self.case.mixing {
            let a = self.case.phase_index(&m.phase).expect("checked phase name");
            for (k, &p) in m.probes.iter().enumerate() {
                if mixing::probe(&self.state.fluid[a], p, self.case.kernel.h).is_none() {
                    return Err(format!(
                        "mixing.probes: probe {k} at ({}, {}, {}) has no particle of `{}` within h = {} m at the start: place it inside the bath",
                        p[0], p[1], p[2], m.phase, self.case.kernel.h
                    ));
                }
            }
        }
        Ok(())
    }

    /// The particle counts at the start, the still bath level, the sources,
    /// and the walls stiffened against the fastest particle they seed.
    fn start_sources(&mut self) -> Result<(), String> {
        let s = &mut self.state;
        s.initial = s
            .fluid
            .iter()
            .zip(&s.deleted)
            .map(|(f, d)| f.len() as u64 + d)
            .collect();
        let phases = &self.case.phases;
        s.bath_phase = (0..phases.len())
            .find(|&a| phases[a].kind == PhaseKind::Liquid && !s.fluid[a].is_empty());
        s.bath_level = s
            .bath_phase
            .and_then(|a| measures::still_level(&s.fluid[a], phases[a].spacing));
        s.emitters = emitters(
            &self.case,
            &self.setup.props,
            &self.setup.interactions,
            s.bath_level.unwrap_or(0.0),
        )?;
        // A nozzle outside the domain or the vessel seeds particles that
        // are deleted the step they appear (issue 17: a lance at x, y = 5, 5
        // was called valid).
        let d = &self.case.domain;
        let leaks = self.setup.vessel.leak_test(self.setup.leak_depth);
        let lances = self.case.lances.len();
        for (k, (_, e)) in s.emitters.iter().enumerate() {
            let source = if k < lances {
                format!("lance.{k}")
            } else {
                format!("tuyere.{}", k - lances)
            };
            for (j, nozzle) in e.nozzles().iter().enumerate() {
                let p = nozzle.exit;
                let outside =
                    (0..3).any(|c| !(d.is_periodic(c) || (p[c] >= d.min[c] && p[c] <= d.max[c])));
                if outside || leaks(p) {
                    return Err(format!(
                        "{source}: nozzle {j}'s exit at ({:.4}, {:.4}, {:.4}) m lies {}: every particle it seeds would be deleted at once",
                        p[0],
                        p[1],
                        p[2],
                        if outside {
                            "outside the domain"
                        } else {
                            "beyond the vessel's walls"
                        }
                    ));
                }
            }
        }
        s.level_time = self
            .case
            .lances
            .first()
            .map(|l| l.start_time)
            .filter(|&t| t > 0.0);
        // Walls also stop the fastest particle a source seeds within a
        // fraction of a spacing: gas rebounding from the bath at jet speed
        // otherwise passes through them (its own rho0 c^2 is tiny). Only
        // for the phases sources seed: a liquid under the jet moves far
        // slower, and a compressible one (the thesis' k = 12 steel) rests
        // with its bottom layer in the contact range, where walls ten
        // times stiffer chatter (omega dt near 1 at its 5e-4 s) and throw
        // a bath settled without the lance up.
        let factor = self.setup.numerics.wall_impact_factor;
        for (a, (p, cfg)) in self
            .setup
            .props
            .iter_mut()
            .zip(&self.case.phases)
            .enumerate()
        {
            let v = (s.emitters.iter())
                .filter(|(b, _)| *b == a)
                .map(|(_, e)| e.speed_limit())
                .fold(0.0, Real::max);
            let impact = factor * p.rest_density * v * v / cfg.spacing;
            p.wall.contact_stiffness = p.wall.contact_stiffness.max(impact);
        }
        Ok(())
    }

    /// Fluid particles the case starts with: blocks, fills, CSV rows.
    pub fn count_initial_particles(case: &Case) -> usize {
        let spacing = |phase: &str| {
            let a = case.phase_index(phase).expect("checked phase name");
            case.phases[a].spacing
        };
        let blocks: usize = case
            .blocks
            .iter()
            .map(|b| geometry::lattice_count(b.min, b.max, spacing(&b.phase)))
            .sum();
        let vessel = Vessel::of(case);
        let fills: usize = case
            .fills
            .iter()
            .map(|f| {
                let lattice = vessel.fill(spacing(&f.phase), f.height);
                lattice.iter().filter(|p| f.keeps(p[2])).count()
            })
            .sum();
        blocks + fills + case.initial.iter().map(|i| i.rows.len()).sum::<usize>()
    }
}

/// The constants of phase `p`: its equation of state, surface threshold,
/// density normalisation and wall calibration.
fn phase_props(
    case: &Case,
    p: &PhaseCfg,
    disc: &Discretisation,
    numerics: &Numerics,
    wall_spacing: Real,
) -> PhaseProps {
    let h = case.kernel.h;
    let mass = p.mass();
    let dx = p.spacing;
    let eos = Eos::from_cfg(p);
    let density_w = |r2: Real| disc.pairs.density_w(r2);
    let sums = geometry::lattice_sums(dx, h, density_w);
    let slack = match p.kind {
        PhaseKind::Gas => numerics.wall_normal_slack_gas,
        PhaseKind::Liquid => numerics.wall_normal_slack_liquid,
    };
    // Stiff against impacts (rho0 c^2) and against the deepest hydrostatic
    // load: a column the domain's height presses into the wall by under a
    // tenth of a spacing.
    let height = case.domain.max[2] - case.domain.min[2];
    let stiffness = (p.rest_density * eos.sound_speed().powi(2))
        .max(numerics.wall_load_factor * p.rest_density * case.simulation.gravity_norm() * height)
        / dx;
    let wall = WallProps::calibrate(
        dx,
        mass,
        h,
        sums,
        wall_spacing,
        case.boundary.layers,
        density_w,
        slack * dx,
        stiffness,
    );
    PhaseProps {
        name: p.name.clone(),
        mass,
        rest_density: p.rest_density,
        eos,
        viscosity: p.viscosity,
        surface_tension: p.surface_tension,
        surface_threshold: p.surface_threshold.unwrap_or(disc.surface_threshold / h),
        density_norm: if disc.normalise_density {
            1.0 / (dx.powi(3) * sums.0)
        } else {
            1.0
        },
        wall,
        hydrostatic: (disc.hydrostatic_split && p.kind == PhaseKind::Liquid)
            .then(|| hydrostatic_weight(p.rest_density, case.simulation.gravity))
            .flatten(),
        completion: Vec::new(),
    }
}

/// rho0 |g|, the hydrostatic background's gradient, where gravity points
/// along -z (the surface map's columns are vertical); None otherwise.
fn hydrostatic_weight(rest_density: Real, g: [Real; 3]) -> Option<Real> {
    (g[0] == 0.0 && g[1] == 0.0 && g[2] < 0.0).then(|| rest_density * -g[2])
}

/// The particles of the blocks, fills and CSV rows, at rest in hydrostatic
/// balance below their top (a saved state keeps its density).
fn initial_particles(
    case: &Case,
    props: &[PhaseProps],
    vessel: &Vessel,
    continuity: bool,
) -> Vec<PhaseParticles> {
    let mut fluid: Vec<PhaseParticles> = case
        .phases
        .iter()
        .map(|_| PhaseParticles::default())
        .collect();
    let hydrostatic = |f: &mut PhaseParticles, a: usize, start: usize, top: Real| {
        f.fit_derived(continuity);
        let (eos, rho0, g) = (
            props[a].eos,
            props[a].rest_density,
            -case.simulation.gravity[2],
        );
        for i in start..f.len() {
            f.density[i] = eos.density(rho0 * g * (top - f.pos.z[i]).max(0.0));
        }
    };
    let index = |phase: &str| case.phase_index(phase).expect("checked phase name");
    for b in &case.blocks {
        let a = index(&b.phase);
        let f = &mut fluid[a];
        let start = f.len();
        for p in geometry::lattice_block(b.min, b.max, case.phases[a].spacing) {
            f.push(p, b.velocity);
        }
        hydrostatic(f, a, start, b.max[2]);
    }
    for fill in &case.fills {
        let a = index(&fill.phase);
        let f = &mut fluid[a];
        let start = f.len();
        for p in vessel.fill(case.phases[a].spacing, fill.height) {
            if fill.keeps(p[2]) {
                f.push(p, [0.0; 3]);
            }
        }
        hydrostatic(f, a, start, fill.height);
    }
    for init in &case.initial {
        let a = index(&init.phase);
        let f = &mut fluid[a];
        let start = f.len();
        for row in &init.rows {
            f.push(row.pos, row.vel);
        }
        // A saved state carries its density; a bare point set starts hydrostatic.
        let top = init
            .rows
            .iter()
            .map(|r| r.pos[2])
            .fold(Real::MIN, Real::max)
            + 0.5 * case.phases[a].spacing;
        hydrostatic(f, a, start, top);
        for (k, row) in init.rows.iter().enumerate() {
            if let Some(rho) = row.density {
                f.density[start + k] = rho;
            }
        }
    }
    fluid
}

/// The wall particles in cell order, their cell list, and their positions
/// at t = 0 (a turning drum is placed from them).
fn walls(
    case: &Case,
    vessel: &Vessel,
    grid: &Grid,
    wall_spacing: Real,
    periodic: [bool; 3],
) -> (BoundaryParticles, CellList, Vec<[Real; 3]>) {
    let mut boundary = BoundaryParticles::default();
    for p in vessel.walls(wall_spacing, case.boundary.layers, periodic) {
        boundary.pos.push(p);
    }
    boundary.vel = Vec3s::zeros(boundary.len());
    let mut cells = CellList::default();
    let mut order = Vec::new();
    cells.build(grid, &boundary.pos, &mut order);
    boundary.pos.permute(&order, &mut Vec::new());
    let reference: Vec<[Real; 3]> = (0..boundary.len()).map(|i| boundary.pos.get(i)).collect();
    if let Vessel::Drum(d) = vessel {
        d.rotate(&reference, 0.0, &mut boundary.pos, &mut boundary.vel);
    }
    (boundary, cells, reference)
}

/// The lances, then the tuyeres, each with the phase it seeds; a lance
/// given a height above the bath is placed over `bath_level`. A tuyere
/// whose gas is dispersed in a liquid seeds over the bubble it forms
/// (`physics::drag::detached_bubble_diameter`) where that is wider than
/// its exit: its particles are the parts of that bubble, not a chain of
/// them leaving one point faster than they can clear it.
fn emitters(
    case: &Case,
    props: &[PhaseProps],
    interactions: &Interactions,
    bath_level: Real,
) -> Result<Vec<(usize, Emitter)>, String> {
    let seed = case.simulation.seed;
    let mut out = Vec::new();
    for (k, l) in case.lances.iter().enumerate() {
        let a = case.phase_index(&l.phase).expect("checked phase name");
        let (m, dx) = (props[a].mass, case.phases[a].spacing);
        let e = Emitter::lance(l, m, dx, bath_level, seed, out.len() as u64)
            .map_err(|e| format!("lance.{k}: {e}"))?;
        out.push((a, e));
    }
    for (k, t) in case.tuyeres.iter().enumerate() {
        let a = case.phase_index(&t.phase).expect("checked phase name");
        let (m, dx) = (props[a].mass, case.phases[a].spacing);
        let g = crate::math::norm(case.simulation.gravity);
        let forms = match t.particle_rate(m) {
            Some(r) if !interactions.drag[a].is_empty() && g > 0.0 => {
                detached_bubble_diameter(r * m / props[a].rest_density, g)
            }
            _ => 0.0,
        };
        let e = Emitter::tuyere(t, t.diameter.max(forms), m, dx, seed, out.len() as u64)
            .map_err(|e| format!("tuyere.{k}: {e}"))?;
        out.push((a, e));
    }
    Ok(out)
}

/// Each DEM pair's contact law (`[dem]` with the pair's `[[interaction]]`
/// constants, the last entry naming it) and the reduced mass of its
/// particles.
fn contact_laws(
    case: &Case,
    interactions: &Interactions,
    props: &[PhaseProps],
    h: Real,
) -> ContactLaws {
    let n = props.len();
    let laws = (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
        .filter(|&(a, b)| interactions.table[a][b] == PairModel::Dem)
        .map(|(a, b)| {
            let (na, nb) = (&case.phases[a].name, &case.phases[b].name);
            let cfg = case
                .interactions
                .iter()
                .rev()
                .find(|it| it.pairs(na, nb))
                .map_or_else(|| case.dem.clone(), |it| it.contact(&case.dem));
            let (ma, mb) = (props[a].mass, props[b].mass);
            (a, b, Contact::new(&cfg, h), ma * mb / (ma + mb))
        });
    ContactLaws::new(n, Contact::new(&case.dem, h).reach, laws)
}
