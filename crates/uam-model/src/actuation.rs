//! Actuation (paper Eq. 30-32): the control matrix N, the frame map H(q) and the input matrix
//! `B(q) = H(q) N` from `u = [F1, F2, F3, F4, tau_m1, tau_m2]` to generalized forces.
//!
//! N's rows follow the paper: `[0, 0, T, tau_z, tau_y, tau_x, tau_m1, tau_m2]` (body-frame
//! thrust along z_b, then body torques about z_b, y_b, x_b as in Eq. 31's rows for psi, theta,
//! phi). Row 4 takes its signs from the spin directions in the robot data (Eq. 28), not from
//! Eq. 31's printed `gamma1, -gamma2, gamma3, -gamma4`. H maps them to the world frame and to the
//! Euler coordinates: `H = blkdiag(R_b, W^T P, I_2)` with P reversing (z, y, x) to (x, y, z);
//! `W^T` is the paper's `T_b^T R_b`.

use nalgebra::{Matrix3, Vector3, Vector4};

use crate::math::{
    EulerTrig, Matrix8, Matrix8x6, Vector6, Vector8, euler_rates_to_body, rotation_zyx,
};
use crate::rotor::RotorSet;

/// The 8x6 control matrix N of Eq. 31 (with the Eq. 28 yaw signs).
pub fn control_matrix(rotors: &RotorSet) -> Matrix8x6 {
    let w = rotors.wrench_matrix();
    let mut n = Matrix8x6::zeros();
    for j in 0..4 {
        n[(2, j)] = w[(0, j)]; // thrust
        n[(3, j)] = w[(3, j)]; // tau_z
        n[(4, j)] = w[(2, j)]; // tau_y
        n[(5, j)] = w[(1, j)]; // tau_x
    }
    n[(6, 4)] = 1.0;
    n[(7, 5)] = 1.0;
    n
}

/// The 8x8 frame map H(q) of Eq. 32.
pub fn frame_matrix(q: &Vector8) -> Matrix8 {
    let r = rotation_zyx(q[3], q[4], q[5]);
    let wt = euler_rates_to_body(q[4], q[5]).transpose();
    let mut p = Matrix3::zeros();
    p[(0, 2)] = 1.0;
    p[(1, 1)] = 1.0;
    p[(2, 0)] = 1.0;
    let mut h = Matrix8::zeros();
    h.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    h.fixed_view_mut::<3, 3>(3, 3).copy_from(&(wt * p));
    h[(6, 6)] = 1.0;
    h[(7, 7)] = 1.0;
    h
}

/// `B(q) = H(q) N` (8x6).
pub fn input_matrix(rotors: &RotorSet, q: &Vector8) -> Matrix8x6 {
    frame_matrix(q) * control_matrix(rotors)
}

/// Generalized forces of the inputs, `B(q) u`, without forming B. `scale` multiplies every
/// element of N (1 nominal; the paper's actuator loss uses 0.9).
pub fn generalized_forces(rotors: &RotorSet, q: &Vector8, u: &Vector6, scale: f64) -> Vector8 {
    let trig = EulerTrig::new(q[3], q[4], q[5]);
    generalized_forces_in(rotors, &trig.rotation(), &trig.rates_to_body(), u, scale)
}

/// [`generalized_forces`] at a known attitude: `R_b` and `W` already evaluated.
pub fn generalized_forces_in(
    rotors: &RotorSet,
    r: &Matrix3<f64>,
    w: &Matrix3<f64>,
    u: &Vector6,
    scale: f64,
) -> Vector8 {
    let wrench = rotors.wrench(&Vector4::new(u[0], u[1], u[2], u[3])) * scale;
    wrench_forces(r, w, &wrench, [u[4] * scale, u[5] * scale])
}

/// [`generalized_forces`] at a known attitude (`R_b` and `W` already evaluated): the rotors'
/// body wrench `wrench = [T, tau_x, tau_y, tau_z]` (N, N m, body frame, effectiveness
/// included) and the joint torques `joints` (N m).
pub fn wrench_forces(
    r: &Matrix3<f64>,
    w: &Matrix3<f64>,
    wrench: &Vector4<f64>,
    joints: [f64; 2],
) -> Vector8 {
    let f = r.column(2) * wrench[0];
    let t = w.transpose() * Vector3::new(wrench[1], wrench[2], wrench[3]);
    Vector8::from_column_slice(&[f.x, f.y, f.z, t.x, t.y, t.z, joints[0], joints[1]])
}

/// Generalized force of a body-frame torque `tau_b` (N m) on the base: `W^T tau_b` in the
/// Euler rows, zero elsewhere.
pub fn body_torque_forces(q: &Vector8, tau_b: &Vector3<f64>) -> Vector8 {
    torque_forces(&euler_rates_to_body(q[4], q[5]), tau_b)
}

/// [`body_torque_forces`] with `W(theta, phi)` already evaluated.
pub fn torque_forces(w: &Matrix3<f64>, tau_b: &Vector3<f64>) -> Vector8 {
    let t = w.transpose() * tau_b;
    let mut out = Vector8::zeros();
    out[3] = t.x;
    out[4] = t.y;
    out[5] = t.z;
    out
}

/// Generalized force of a world-frame force (N) applied at the base origin.
pub fn base_force_forces(f_world: &Vector3<f64>) -> Vector8 {
    let mut out = Vector8::zeros();
    out[0] = f_world.x;
    out[1] = f_world.y;
    out[2] = f_world.z;
    out
}
