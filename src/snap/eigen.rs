//! Eigenvectors of symmetric 3×3 matrices, sorted, for the normal scatters.

use glam::{DMat3, DVec3};

/// Eigenvalues in decreasing order, with their unit eigenvectors.
pub fn symmetric_eigen(m: DMat3) -> ([f64; 3], [DVec3; 3]) {
    let (a, v) = crate::eigen::jacobi(m.to_cols_array_2d());
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
    let values = idx.map(|i| a[i]);
    let vectors = idx.map(|i| DVec3::new(v[0][i], v[1][i], v[2][i]).normalize());
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_rotated_diagonal_matrix() {
        let r = DMat3::from_quat(glam::DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -0.7, 1.1));
        let m = r * DMat3::from_diagonal(DVec3::new(1.0, 5.0, 2.0)) * r.transpose();
        let (values, vectors) = symmetric_eigen(m);
        assert!((values[0] - 5.0).abs() < 1e-12 && (values[2] - 1.0).abs() < 1e-12);
        assert!((vectors[0].dot(r.y_axis).abs() - 1.0).abs() < 1e-12);
        assert!((vectors[2].dot(r.x_axis).abs() - 1.0).abs() < 1e-12);
    }
}
