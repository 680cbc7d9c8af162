use super::*;
use crate::Real;
use crate::particles::Vec3s;
use proptest::prelude::*;

fn brute(pos: &Vec3s, q: [Real; 3], h: Real, period: [Option<Real>; 3]) -> Vec<usize> {
    let mut out = Vec::new();
    for j in 0..pos.len() {
        let p = pos.get(j);
        let mut r2 = 0.0;
        for a in 0..3 {
            let mut d = q[a] - p[a];
            if let Some(l) = period[a] {
                d -= l * (d / l).round();
            }
            r2 += d * d;
        }
        if r2 < h * h {
            out.push(j);
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn cell_list_matches_brute_force(
        pts in prop::collection::vec((0.0..1.0f64, 0.0..0.5f64, 0.0..0.7f64), 1..400),
        h in 0.08..0.2f64,
        px in any::<bool>(), py in any::<bool>(), pz in any::<bool>(),
    ) {
        let min = [0.0, 0.0, 0.0];
        let max = [1.0, 0.5, 0.7];
        let periodic = [px, py && 0.5 >= 3.0 * h, pz && 0.7 >= 3.0 * h];
        let grid = Grid::new(min, max, h, periodic);
        let mut pos = Vec3s::default();
        for &(x, y, z) in &pts { pos.push([x, y, z]); }
        let mut cells = CellList::default();
        let mut order = Vec::new();
        cells.build(&grid, &pos, &mut order);
        let mut sorted = pos.clone();
        sorted.permute(&order, &mut Vec::new());
        let period = [0, 1, 2].map(|a| periodic[a].then(|| max[a] - min[a]));
        for i in 0..sorted.len() {
            let q = sorted.get(i);
            let mut found = Vec::new();
            for &Run { start: s, end: e, shift, .. } in grid.runs(cells.coords(&grid, i), q, h, &cells.cell_start).iter() {
                for j in s..e {
                    let p = sorted.get(j);
                    let d = [q[0] - shift[0] - p[0], q[1] - shift[1] - p[1], q[2] - shift[2] - p[2]];
                    if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < h * h { found.push(j); }
                }
            }
            found.sort();
            let expect = brute(&sorted, q, h, period);
            prop_assert_eq!(&found, &expect);
            // The hit lists the force pass uses: the same particles,
            // with d and r^2 of the nearest image, in whole lanes.
            let mut hits = Hits::default();
            hits.collect(&grid.runs(cells.coords(&grid, i), q, h, &cells.cell_start), q, h, &sorted);
            let mut listed = Vec::new();
            let mut valid_lanes = 0.0;
            for lanes in hits.chunks() {
                let (d, r2, valid) = (lanes.d.map(|v| v.to_array()), lanes.r2.to_array(), lanes.valid.to_array());
                for l in 0..HIT_LANES {
                    valid_lanes += valid[l];
                    if valid[l] > 0.0 {
                        let j = lanes.j[l];
                        prop_assert!((d[0][l].powi(2) + d[1][l].powi(2) + d[2][l].powi(2) - r2[l]).abs() < 1e-12);
                        prop_assert!(r2[l] < h * h);
                        listed.push(j);
                    }
                }
            }
            prop_assert_eq!(valid_lanes as usize, hits.len());
            listed.sort();
            prop_assert_eq!(listed, expect);
        }
    }
}
