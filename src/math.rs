//! Small vector helpers on `[Real; 3]`.

use crate::Real;

#[inline(always)]
pub fn add(a: [Real; 3], b: [Real; 3]) -> [Real; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub(a: [Real; 3], b: [Real; 3]) -> [Real; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub fn scale(a: [Real; 3], s: Real) -> [Real; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub fn dot(a: [Real; 3], b: [Real; 3]) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn cross(a: [Real; 3], b: [Real; 3]) -> [Real; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// |a|.
#[inline(always)]
pub fn norm(a: [Real; 3]) -> Real {
    dot(a, a).sqrt()
}

/// The inverse of the 3 x 3 matrix `m` by its cofactors; None when its
/// determinant is below `min_det` in magnitude.
pub fn inverse3(m: &[[Real; 3]; 3], min_det: Real) -> Option<[[Real; 3]; 3]> {
    let c = |r: usize, k: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
        m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    (det.abs() >= min_det).then(|| [0, 1, 2].map(|r| [0, 1, 2].map(|k| c(k, r) / det)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_times_the_matrix_is_the_identity() {
        let m = [[2.0, 0.5, -1.0], [0.3, 1.5, 0.2], [-0.4, 0.1, 0.9]];
        let inv = inverse3(&m, 1e-12).unwrap();
        for (r, row) in m.iter().enumerate() {
            for k in 0..3 {
                let p: Real = row.iter().zip(&inv).map(|(a, b)| a * b[k]).sum();
                assert!(
                    (p - if r == k { 1.0 } else { 0.0 }).abs() < 1e-14,
                    "{r} {k} {p}"
                );
            }
        }
        assert_eq!(
            inverse3(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]], 1e-12),
            None
        );
    }
}
