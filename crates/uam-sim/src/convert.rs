//! The one place where nalgebra (the model's math) meets glam (Rapier 0.36's public math).

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use uam_model::Transform;

/// nalgebra vector to glam.
pub(crate) fn vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// glam vector to nalgebra.
pub(crate) fn na_vec(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// Rotation matrix to glam quaternion.
pub(crate) fn quat(r: &Matrix3<f64>) -> Rotation {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    Rotation::from_xyzw(q.i, q.j, q.k, q.w)
}

/// glam quaternion to rotation matrix.
pub(crate) fn na_rot(q: Rotation) -> Matrix3<f64> {
    UnitQuaternion::new_normalize(Quaternion::new(q.w, q.x, q.y, q.z))
        .to_rotation_matrix()
        .into_inner()
}

/// Model transform to Rapier pose.
pub(crate) fn pose(t: &Transform) -> Pose {
    Pose::from_parts(vec(&t.p), quat(&t.r))
}

/// Rapier pose to model transform.
pub(crate) fn transform(p: &Pose) -> Transform {
    Transform::new(na_rot(p.rotation), na_vec(p.translation))
}

/// Scaled axis (rotation vector) of a rotation matrix.
pub(crate) fn scaled_axis(r: &Matrix3<f64>) -> Vector3<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)).scaled_axis()
}

#[cfg(test)]
mod tests {
    use super::*;
    use uam_model::math::rotation_zyx;

    #[test]
    fn conversions_round_trip() {
        let t = Transform::new(rotation_zyx(0.3, -0.2, 1.1), Vector3::new(1.0, -2.0, 0.5));
        let back = transform(&pose(&t));
        assert!((back.r - t.r).norm() < 1e-14 && (back.p - t.p).norm() < 1e-15);
        let p = pose(&t);
        let x = Vector3::new(0.1, 0.2, 0.3);
        assert!((na_vec(p.transform_point(vec(&x))) - t.apply(&x)).norm() < 1e-14);
    }
}
