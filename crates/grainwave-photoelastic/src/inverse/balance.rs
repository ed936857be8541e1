//! Force balance of rim contacts as linear equations A·p = 0, p = (F_n,0, F_t,0, F_n,1, …).

use nalgebra::{DMatrix, DVector};

/// The balance matrix A (3 × 2z): rows ΣF_x, ΣF_y, ΣF_t for p = (F_n,0, F_t,0, …).
pub(super) fn balance_matrix(angles: &[f64]) -> DMatrix<f64> {
    let mut a = DMatrix::zeros(3, 2 * angles.len());
    for (k, &beta) in angles.iter().enumerate() {
        let (s, c) = beta.sin_cos();
        a[(0, 2 * k)] = -c;
        a[(0, 2 * k + 1)] = -s;
        a[(1, 2 * k)] = -s;
        a[(1, 2 * k + 1)] = c;
        a[(2, 2 * k + 1)] = 1.0;
    }
    a
}

/// An orthonormal basis (columns) of the null space of `a`.
pub(super) fn null_space(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.ncols();
    // eigen-decomposition of AᵀA: eigenvectors with ~zero eigenvalue span the null space
    let ata = a.transpose() * a;
    let eig = ata.symmetric_eigen();
    let max = eig.eigenvalues.iter().cloned().fold(0.0, f64::max).max(1e-300);
    let cols: Vec<DVector<f64>> = (0..n)
        .filter(|&k| eig.eigenvalues[k] < 1e-10 * max)
        .map(|k| eig.eigenvectors.column(k).into_owned())
        .collect();
    if cols.is_empty() {
        return DMatrix::zeros(n, 0);
    }
    DMatrix::from_columns(&cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn balance_null_space_of_two_opposite_contacts_is_one_diametric_mode() {
        let a = balance_matrix(&[0.5 * PI, 1.5 * PI]);
        let n = null_space(&a);
        assert_eq!(n.ncols(), 1);
        // equal normal forces, no tangential component
        let v = n.column(0);
        assert!((v[0] - v[2]).abs() < 1e-12 && v[1].abs() < 1e-12 && v[3].abs() < 1e-12);
        // three contacts in general position: 3 free parameters
        assert_eq!(null_space(&balance_matrix(&[0.1, 2.0, 4.0])).ncols(), 3);
    }
}
