//! The interaction table: the one place that decides which phases meet how.
//! Each pair of phases sums SPH, meets by DEM contact, or does not meet;
//! a gas among a liquid it meets by DEM feels that liquid's buoyancy. The
//! passes read their neighbour sets from here: the density and force sums
//! over `sph`, the contact list over `dem`, the buoyancy fit over
//! `buoyancy`. Every phase sums the walls.

use crate::case::{Case, Coupling, PairModel, PhaseKind, Scheme};

#[derive(Debug, Clone)]
pub struct Interactions {
    /// table[a][b]: how phase a meets phase b (symmetric).
    pub table: Vec<Vec<PairModel>>,
    /// sph[a]: the phases whose particles phase a sums by SPH, itself first.
    pub sph: Vec<Vec<usize>>,
    /// dem[a]: the phases phase a meets by DEM contact.
    pub dem: Vec<Vec<usize>>,
    /// completion[a]: the heavier DEM partners whose particles count in
    /// phase a's density sum (`dem.density_completion`, thesis scheme).
    pub completion: Vec<Vec<usize>>,
    /// buoyancy[a]: the liquid phases whose pressure lifts gas phase a.
    pub buoyancy: Vec<Vec<usize>>,
    /// drag[a]: the liquid phases gas phase a is dispersed in as bubbles
    /// (empty for a liquid: the drag pass runs from the gas's side).
    pub drag: Vec<Vec<usize>>,
}

impl Interactions {
    /// Pure SPH puts every pair in the SPH sums; SPH-DEM keeps SPH between
    /// phases of one kind (steel and slag) and puts DEM between a liquid and
    /// a gas; `[[interaction]]` entries override single pairs. Buoyancy
    /// (`dem.buoyancy`) lifts a gas by the liquids it meets by DEM or is
    /// dispersed in; a dispersed gas is also dragged by its liquid.
    pub fn of(case: &Case) -> Self {
        let kinds: Vec<PhaseKind> = case.phases.iter().map(|p| p.kind).collect();
        let n = kinds.len();
        let mut table: Vec<Vec<PairModel>> = kinds
            .iter()
            .map(|ka| {
                kinds
                    .iter()
                    .map(|kb| {
                        if case.simulation.coupling == Coupling::SphDem && ka != kb {
                            PairModel::Dem
                        } else {
                            PairModel::Sph
                        }
                    })
                    .collect()
            })
            .collect();
        for it in &case.interactions {
            let index = |name: &str| case.phase_index(name).expect("checked phase name");
            let (a, b) = (index(&it.phases[0]), index(&it.phases[1]));
            table[a][b] = it.model;
            table[b][a] = it.model;
        }
        let sph = (0..n)
            .map(|a| {
                std::iter::once(a)
                    .chain((0..n).filter(|&b| b != a && table[a][b] == PairModel::Sph))
                    .collect()
            })
            .collect();
        let dem: Vec<Vec<usize>> = (0..n)
            .map(|a| (0..n).filter(|&b| table[a][b] == PairModel::Dem).collect())
            .collect();
        // The lighter side of a DEM pair completes its sum with the heavier,
        // in the one scheme that sums density (wcsph integrates it).
        let completes = case.dem.density_completion && case.simulation.scheme == Scheme::Thesis;
        let density = |a: usize| case.phases[a].rest_density;
        let completion = (0..n)
            .map(|a| {
                dem[a]
                    .iter()
                    .copied()
                    .filter(|&b| completes && density(b) > density(a))
                    .collect()
            })
            .collect();
        let buoyancy = (0..n)
            .map(|a| {
                if !case.dem.buoyancy || kinds[a] != PhaseKind::Gas {
                    return Vec::new();
                }
                (0..n)
                    .filter(|&b| kinds[b] == PhaseKind::Liquid)
                    .filter(|&b| matches!(table[a][b], PairModel::Dem | PairModel::Dispersed))
                    .collect()
            })
            .collect();
        let drag = (0..n)
            .map(|a| {
                (0..n)
                    .filter(|&b| kinds[a] == PhaseKind::Gas && table[a][b] == PairModel::Dispersed)
                    .collect()
            })
            .collect();
        Self {
            table,
            sph,
            dem,
            completion,
            buoyancy,
            drag,
        }
    }

    /// Whether any pair meets by DEM contact.
    pub fn any_dem(&self) -> bool {
        self.dem.iter().any(|d| !d.is_empty())
    }
}
