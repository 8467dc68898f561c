//! Lagrangian dynamics of the 8-DoF aerial manipulator (paper Eq. 30):
//! `M(q) q_dd + C(q, q_d) q_d + G(q) = tau`, in the paper's coordinates
//! `q = [x, y, z, psi, theta, phi, theta1, theta2]` and the generalized forces conjugate to them.
//!
//! Method (docs/dynamics.md): with the body-frame velocity `nu = S(q) q_d`,
//! `S = blkdiag(R^T, W, I_2)` (`v_b = R^T p_dot`, `omega_b = W Phi_dot`), the kinetic energy is
//! `1/2 nu^T K(theta) nu`, where `K` depends on the joint angles only and sums each body's
//! `A_i^T diag(m_i I, I_i) A_i` (`A_i` maps `nu` to the body's CoM velocity and angular velocity,
//! in base-frame components). Then `M = S^T K S`. The velocity-product forces come from a
//! Newton-Euler pass over the three bodies in the (rotating) base frame, and the Coriolis matrix
//! `C = S^T K S_dot + S^T C_nu S` uses a body-frame factor `C_nu` with `K_dot - 2 C_nu` skew, so
//! `M_dot - 2 C` is skew-symmetric (Eq. 51). Exact, not the small-angle Eq. 20-22.

use std::sync::Arc;

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::cholesky::MassCholesky;
use crate::error::ModelError;
use crate::kinematics::{ArmFrames, StateFrames};
use crate::math::{EulerTrig, Matrix8, Vector8, skew};
use crate::robot::{RigidBody, RobotModel, SharedRobot};

/// A payload rigidly held at the end effector (the grasped object), for the model's plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the end-effector frame (m).
    pub offset: Vector3<f64>,
    /// Inertia about its centre of mass, end-effector axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// A point mass `mass` (kg) at `offset` (m, end-effector frame).
    pub fn point(mass: f64, offset: Vector3<f64>) -> Self {
        Self {
            mass,
            offset,
            inertia: Matrix3::zeros(),
        }
    }

    /// A solid cube of side `side` (m) centred at `offset` (end-effector frame).
    pub fn cube(mass: f64, side: f64, offset: Vector3<f64>) -> Self {
        Self {
            mass,
            offset,
            inertia: Matrix3::identity() * (mass * side * side / 6.0),
        }
    }

    fn check(&self) -> Result<(), ModelError> {
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return Err(ModelError::NonPositiveMass {
                link: "payload".into(),
                mass: self.mass,
            });
        }
        if self
            .offset
            .iter()
            .chain(self.inertia.iter())
            .any(|x| !x.is_finite())
        {
            return Err(ModelError::NonFinite {
                what: "payload offset or inertia".into(),
            });
        }
        Ok(())
    }
}

/// `M`, `C q_d` and `G` at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsTerms {
    /// Mass matrix M(q), 8x8 symmetric positive definite (kg, kg m, kg m^2).
    pub mass_matrix: Matrix8,
    /// Velocity-product forces C(q, q_d) q_d (N, N m), dim 8.
    pub coriolis: Vector8,
    /// Gravity forces G(q) (N, N m), dim 8.
    pub gravity: Vector8,
}

/// The inertial model: the robot's three bodies (payload merged into link 2) and its joints.
/// Immutable; every evaluation works on the stack and allocates nothing.
#[derive(Debug, Clone)]
pub struct Dynamics {
    robot: Arc<RobotModel>,
    bodies: [RigidBody; 3],
    total_mass: f64,
    gravity: f64,
}

/// How many arm joints move each body (base, link 1, link 2): the Jacobian columns beyond
/// are zero.
const MOVED_BY: [usize; 3] = [0, 1, 2];

/// The blocks of the body-frame mass matrix (see [`Dynamics::body_mass`]).
struct BodyMass {
    /// Total mass (kg).
    total: f64,
    /// First mass moment `sum m_i c_i` (kg m, base frame).
    h: Vector3<f64>,
    k_ww: Matrix3<f64>,
    k_vt: SMatrix<f64, 3, 2>,
    k_wt: SMatrix<f64, 3, 2>,
    k_tt: nalgebra::Matrix2<f64>,
}

/// Per-evaluation kinematics of the three bodies, base-frame components.
struct BodyKinematics {
    frames: ArmFrames,
    /// CoM positions (m).
    c: [Vector3<f64>; 3],
    /// Inertias about the CoMs (kg m^2).
    inertia: [Matrix3<f64>; 3],
    /// CoM Jacobians w.r.t. (theta1, theta2), columns.
    jc: [[Vector3<f64>; 2]; 3],
    /// Angular-velocity Jacobians w.r.t. (theta1, theta2), columns.
    jw: [[Vector3<f64>; 2]; 3],
}

/// Joint-rate-dependent velocities of the three bodies relative to the base frame.
struct RelativeMotion {
    /// Angular velocity relative to the base (rad/s).
    omega_r: [Vector3<f64>; 3],
    /// CoM velocity relative to the base (m/s).
    c_dot: [Vector3<f64>; 3],
    /// CoM acceleration relative to the base at zero joint acceleration (m/s^2).
    c_ddot: [Vector3<f64>; 3],
    /// Angular acceleration relative to the base at zero joint acceleration (rad/s^2).
    omega_r_dot: [Vector3<f64>; 3],
    /// d/dt of the joint-2 axis (1/s).
    a2_dot: Vector3<f64>,
    /// Joint-2 origin velocity relative to the base (m/s).
    o2_dot: Vector3<f64>,
}

impl Dynamics {
    /// The robot without payload (shared if given as an `Arc`, [`SharedRobot`]).
    pub fn new(robot: impl SharedRobot) -> Self {
        let robot = robot.shared();
        let bodies = robot.bodies;
        Self {
            total_mass: bodies.iter().map(|b| b.mass).sum(),
            bodies,
            gravity: robot.gravity,
            robot,
        }
    }

    /// The robot holding `payload` rigidly at the end effector.
    pub fn with_payload(robot: impl SharedRobot, payload: &Payload) -> Result<Self, ModelError> {
        payload.check()?;
        let mut d = Self::new(robot);
        let robot = d.robot.clone();
        let held = RigidBody {
            mass: payload.mass,
            com: payload.offset,
            inertia: payload.inertia,
        }
        .transformed(&robot.tool);
        d.bodies[2] = d.bodies[2].combined(&held);
        d.total_mass += payload.mass;
        Ok(d)
    }

    /// The robot model this was built from.
    pub fn robot(&self) -> &RobotModel {
        &self.robot
    }

    /// The robot model this was built from, to share.
    pub fn shared_robot(&self) -> &Arc<RobotModel> {
        &self.robot
    }

    /// Total mass including any payload (kg).
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// Gravity (m/s^2).
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Mass properties of base, link 1 and link 2 (payload included), in their body frames.
    pub fn bodies(&self) -> &[RigidBody; 3] {
        &self.bodies
    }

    fn body_kinematics(&self, theta1: f64, theta2: f64) -> BodyKinematics {
        let f = ArmFrames::new(&self.robot, theta1, theta2);
        let b = &self.bodies;
        let c = [b[0].com, f.j1 + f.r1 * b[1].com, f.o2 + f.r2 * b[2].com];
        let inertia = [
            b[0].inertia,
            f.r1 * b[1].inertia * f.r1.transpose(),
            f.r2 * b[2].inertia * f.r2.transpose(),
        ];
        let z = Vector3::zeros();
        let jc = [
            [z, z],
            [f.a1.cross(&(c[1] - f.j1)), z],
            [f.a1.cross(&(c[2] - f.j1)), f.a2.cross(&(c[2] - f.o2))],
        ];
        let jw = [[z, z], [f.a1, z], [f.a1, f.a2]];
        BodyKinematics {
            frames: f,
            c,
            inertia,
            jc,
            jw,
        }
    }

    fn relative_motion(k: &BodyKinematics, td1: f64, td2: f64) -> RelativeMotion {
        let f = &k.frames;
        let z = Vector3::zeros();
        let w1 = f.a1 * td1;
        let w2 = w1 + f.a2 * td2;
        let c1d = w1.cross(&(k.c[1] - f.j1));
        let c1dd = w1.cross(&c1d);
        let o2d = w1.cross(&(f.o2 - f.j1));
        let r2 = k.c[2] - f.o2;
        let c2d = o2d + w2.cross(&r2);
        let a2d = w1.cross(&f.a2);
        let w2d = a2d * td2;
        let c2dd = w1.cross(&o2d) + w2d.cross(&r2) + w2.cross(&(c2d - o2d));
        RelativeMotion {
            omega_r: [z, w1, w2],
            c_dot: [z, c1d, c2d],
            c_ddot: [z, c1dd, c2dd],
            omega_r_dot: [z, z, w2d],
            a2_dot: a2d,
            o2_dot: o2d,
        }
    }

    /// The blocks of the body-frame mass matrix `K(theta)` of `nu = [v_b, omega_b, theta_dot]`:
    /// `K = [[m I, -[h]x, K_vt], [[h]x, K_ww, K_wt], [K_vt^T, K_wt^T, K_tt]]`.
    fn body_mass(&self, k: &BodyKinematics) -> BodyMass {
        let mut h = Vector3::zeros();
        let mut k_ww = Matrix3::zeros();
        let mut k_vt = SMatrix::<f64, 3, 2>::zeros();
        let mut k_wt = SMatrix::<f64, 3, 2>::zeros();
        let mut k_tt = nalgebra::Matrix2::zeros();
        for i in 0..3 {
            let m = self.bodies[i].mass;
            let c = k.c[i];
            let inertia = &k.inertia[i];
            h += c * m;
            // -[c]x^2 = |c|^2 I - c c^T (parallel axis).
            k_ww += inertia
                + (Matrix3::from_diagonal_element(c.norm_squared()) - c * c.transpose()) * m;
            for a in 0..MOVED_BY[i] {
                let jc = k.jc[i][a];
                let i_jw = inertia * k.jw[i][a];
                let mut vt = k_vt.column_mut(a);
                vt += jc * m;
                let mut wt = k_wt.column_mut(a);
                wt += c.cross(&jc) * m + i_jw;
                for b in 0..=a {
                    k_tt[(a, b)] += m * jc.dot(&k.jc[i][b]) + k.jw[i][b].dot(&i_jw);
                }
            }
        }
        k_tt[(0, 1)] = k_tt[(1, 0)];
        BodyMass {
            total: self.total_mass,
            h,
            k_ww,
            k_vt,
            k_wt,
            k_tt,
        }
    }

    /// The body-frame mass matrix `K(theta)` (8x8) of `nu = [v_b, omega_b, theta_dot]`.
    fn body_mass_matrix(&self, k: &BodyKinematics) -> Matrix8 {
        let b = self.body_mass(k);
        let mut kk = Matrix8::zeros();
        kk.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(b.total);
        kk.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&b.h)));
        kk.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&b.h));
        kk.fixed_view_mut::<3, 3>(3, 3).copy_from(&b.k_ww);
        kk.fixed_view_mut::<3, 2>(0, 6).copy_from(&b.k_vt);
        kk.fixed_view_mut::<2, 3>(6, 0)
            .copy_from(&b.k_vt.transpose());
        kk.fixed_view_mut::<3, 2>(3, 6).copy_from(&b.k_wt);
        kk.fixed_view_mut::<2, 3>(6, 3)
            .copy_from(&b.k_wt.transpose());
        kk.fixed_view_mut::<2, 2>(6, 6).copy_from(&b.k_tt);
        kk
    }

    /// `M = S^T K S` with `S = blkdiag(R^T, W, I_2)`, written blockwise.
    fn assemble_mass(b: &BodyMass, r: &Matrix3<f64>, w: &Matrix3<f64>) -> Matrix8 {
        let mut m = Matrix8::zeros();
        // R (-[h]x) W = -[R h]x R W.
        let rw = r * w;
        let rh = r * b.h;
        let m_pf = Matrix3::from_columns(&[
            rw.column(0).cross(&rh),
            rw.column(1).cross(&rh),
            rw.column(2).cross(&rh),
        ]);
        let m_pt = r * b.k_vt;
        let m_ff = w.transpose() * (b.k_ww * w);
        let m_ft = w.transpose() * b.k_wt;
        m.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(b.total);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&m_pf);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&m_pf.transpose());
        m.fixed_view_mut::<3, 2>(0, 6).copy_from(&m_pt);
        m.fixed_view_mut::<2, 3>(6, 0).copy_from(&m_pt.transpose());
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&m_ff);
        m.fixed_view_mut::<3, 2>(3, 6).copy_from(&m_ft);
        m.fixed_view_mut::<2, 3>(6, 3).copy_from(&m_ft.transpose());
        m.fixed_view_mut::<2, 2>(6, 6).copy_from(&b.k_tt);
        m
    }

    /// Projects body-frame forces `[f_v, f_w, f_theta]` onto the generalized coordinates: `S^T f`.
    fn project(
        r: &Matrix3<f64>,
        w: &Matrix3<f64>,
        f_v: &Vector3<f64>,
        f_w: &Vector3<f64>,
        f_t: [f64; 2],
    ) -> Vector8 {
        let a = r * f_v;
        let b = w.transpose() * f_w;
        Vector8::from_column_slice(&[a.x, a.y, a.z, b.x, b.y, b.z, f_t[0], f_t[1]])
    }

    fn coriolis_with(
        &self,
        k: &BodyKinematics,
        a: &Attitude,
        omega: &Vector3<f64>,
        qd: &Vector8,
    ) -> Vector8 {
        let (r, w) = (&a.r, &a.w);
        let omega = *omega;
        let rates = Vector3::new(qd[3], qd[4], qd[5]);
        let alpha = a.trig.rates_to_body_dot(qd[4], qd[5]) * rates;
        let rel = Self::relative_motion(k, qd[6], qd[7]);
        let (mut f_v, mut f_w, mut f_t) = (Vector3::zeros(), Vector3::zeros(), [0.0; 2]);
        for i in 0..3 {
            let m = self.bodies[i].mass;
            let c = k.c[i];
            let acc = alpha.cross(&c)
                + omega.cross(&omega.cross(&c))
                + omega.cross(&rel.c_dot[i]) * 2.0
                + rel.c_ddot[i];
            let force = acc * m;
            let big_omega = omega + rel.omega_r[i];
            let inertia = &k.inertia[i];
            let moment = big_omega.cross(&(inertia * big_omega))
                + inertia * (alpha + rel.omega_r_dot[i] - rel.omega_r[i].cross(&omega));
            f_v += force;
            f_w += c.cross(&force) + moment;
            for a in 0..MOVED_BY[i] {
                f_t[a] += k.jc[i][a].dot(&force) + k.jw[i][a].dot(&moment);
            }
        }
        Self::project(r, w, &f_v, &f_w, f_t)
    }

    fn gravity_with(&self, k: &BodyKinematics, r: &Matrix3<f64>, w: &Matrix3<f64>) -> Vector8 {
        // Gravity's generalized force is -dV/dq; G = +dV/dq (left-hand side of Eq. 30).
        let g_b = r.transpose() * Vector3::new(0.0, 0.0, self.gravity);
        let (mut h, mut f_t) = (Vector3::zeros(), [0.0; 2]);
        for i in 0..3 {
            let m = self.bodies[i].mass;
            h += k.c[i] * m;
            for a in 0..MOVED_BY[i] {
                f_t[a] += k.jc[i][a].dot(&g_b) * m;
            }
        }
        Self::project(r, w, &(g_b * self.total_mass), &h.cross(&g_b), f_t)
    }

    /// `M(q)`, `C(q, q_d) q_d` and `G(q)` in one pass.
    pub fn terms(&self, q: &Vector8, qd: &Vector8) -> DynamicsTerms {
        let a = Attitude::new(q);
        let k = self.body_kinematics(q[6], q[7]);
        let omega = a.w * Vector3::new(qd[3], qd[4], qd[5]);
        DynamicsTerms {
            mass_matrix: Self::assemble_mass(&self.body_mass(&k), &a.r, &a.w),
            coriolis: self.coriolis_with(&k, &a, &omega, qd),
            gravity: self.gravity_with(&k, &a.r, &a.w),
        }
    }

    /// Everything forward dynamics needs at `(q, q_d)`, evaluated once: the factorised mass
    /// matrix, `C q_d`, `G` and the frame maps that project body-frame forces (the fast path of
    /// the RK4 plant). Errors if `M` is not positive definite.
    pub fn evaluate(&self, q: &Vector8, qd: &Vector8) -> Result<Evaluation, ModelError> {
        let mut e = Evaluation::unset();
        self.evaluate_into(q, qd, &mut e)?;
        Ok(e)
    }

    /// [`Self::evaluate`] written into `out` (the RK4 plant's own storage: no copy of the
    /// evaluation per stage). On an error `out` is left partly written.
    pub fn evaluate_into(
        &self,
        q: &Vector8,
        qd: &Vector8,
        out: &mut Evaluation,
    ) -> Result<(), ModelError> {
        let a = Attitude::new(q);
        let k = self.body_kinematics(q[6], q[7]);
        let omega = a.w * Vector3::new(qd[3], qd[4], qd[5]);
        if !out
            .mass
            .factorise(&Self::assemble_mass(&self.body_mass(&k), &a.r, &a.w))
        {
            return Err(ModelError::SingularMassMatrix);
        }
        out.coriolis = self.coriolis_with(&k, &a, &omega, qd);
        out.gravity = self.gravity_with(&k, &a.r, &a.w);
        out.rates_to_body = a.w;
        out.frames = StateFrames {
            attitude: a.trig,
            rotation: a.r,
            omega_b: omega,
            arm: k.frames,
        };
        Ok(())
    }

    /// Mass matrix M(q) (8x8).
    pub fn mass_matrix(&self, q: &Vector8) -> Matrix8 {
        let a = Attitude::new(q);
        let k = self.body_kinematics(q[6], q[7]);
        Self::assemble_mass(&self.body_mass(&k), &a.r, &a.w)
    }

    /// Velocity-product forces `C(q, q_d) q_d` (dim 8).
    pub fn coriolis_forces(&self, q: &Vector8, qd: &Vector8) -> Vector8 {
        let a = Attitude::new(q);
        let k = self.body_kinematics(q[6], q[7]);
        let omega = a.w * Vector3::new(qd[3], qd[4], qd[5]);
        self.coriolis_with(&k, &a, &omega, qd)
    }

    /// Gravity forces `G(q) = dV/dq` (dim 8).
    pub fn gravity_forces(&self, q: &Vector8) -> Vector8 {
        let a = Attitude::new(q);
        let k = self.body_kinematics(q[6], q[7]);
        self.gravity_with(&k, &a.r, &a.w)
    }

    /// The Coriolis matrix `C(q, q_d)` (8x8) with `M_dot - 2 C` skew-symmetric and
    /// `C(q, q_d) q_d` equal to [`Self::coriolis_forces`]. Slower than the vector form.
    pub fn coriolis_matrix(&self, q: &Vector8, qd: &Vector8) -> Matrix8 {
        type M6x8 = SMatrix<f64, 6, 8>;
        type M6 = SMatrix<f64, 6, 6>;
        let Attitude { trig, r, w } = Attitude::new(q);
        let w_dot = trig.rates_to_body_dot(qd[4], qd[5]);
        let rates = Vector3::new(qd[3], qd[4], qd[5]);
        let omega = w * rates;
        let k = self.body_kinematics(q[6], q[7]);
        let rel = Self::relative_motion(&k, qd[6], qd[7]);
        let kk = self.body_mass_matrix(&k);

        // J_dot columns of each body (base-frame components).
        let f = &k.frames;
        let z = Vector3::zeros();
        let r2 = k.c[2] - f.o2;
        let jc_dot = [
            [z, z],
            [f.a1.cross(&rel.c_dot[1]), z],
            [
                f.a1.cross(&rel.c_dot[2]),
                rel.a2_dot.cross(&r2) + f.a2.cross(&(rel.c_dot[2] - rel.o2_dot)),
            ],
        ];
        let jw_dot = [[z, z], [z, z], [z, rel.a2_dot]];

        let mut c_nu = Matrix8::zeros();
        for i in 0..3 {
            let m = self.bodies[i].mass;
            let inertia = k.inertia[i];
            let mut a = M6x8::zeros();
            let mut a_dot = M6x8::zeros();
            a.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(1.0);
            a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&k.c[i])));
            a.fixed_view_mut::<3, 3>(3, 3).fill_diagonal(1.0);
            a_dot
                .fixed_view_mut::<3, 3>(0, 3)
                .copy_from(&(-skew(&rel.c_dot[i])));
            for j in 0..2 {
                a.fixed_view_mut::<3, 1>(0, 6 + j).copy_from(&k.jc[i][j]);
                a.fixed_view_mut::<3, 1>(3, 6 + j).copy_from(&k.jw[i][j]);
                a_dot
                    .fixed_view_mut::<3, 1>(0, 6 + j)
                    .copy_from(&jc_dot[i][j]);
                a_dot
                    .fixed_view_mut::<3, 1>(3, 6 + j)
                    .copy_from(&jw_dot[i][j]);
            }
            let mut d = M6::zeros();
            d.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(m);
            d.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
            let big_omega = omega + rel.omega_r[i];
            let mut e = M6::zeros();
            e.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(skew(&omega) * m));
            e.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(-(inertia * skew(&rel.omega_r[i])) - skew(&(inertia * big_omega))));
            c_nu += a.transpose() * (d * a_dot + e * a);
        }

        let mut s = Matrix8::zeros();
        s.fixed_view_mut::<3, 3>(0, 0).copy_from(&r.transpose());
        s.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
        s[(6, 6)] = 1.0;
        s[(7, 7)] = 1.0;
        let mut s_dot = Matrix8::zeros();
        s_dot
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(-(skew(&omega) * r.transpose())));
        s_dot.fixed_view_mut::<3, 3>(3, 3).copy_from(&w_dot);
        s.transpose() * (kk * s_dot + c_nu * s)
    }

    /// Kinetic energy `1/2 q_d^T M q_d` (J).
    pub fn kinetic_energy(&self, q: &Vector8, qd: &Vector8) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }

    /// Gravitational potential energy `sum m_i g z_ci` (J), zero at z = 0.
    pub fn potential_energy(&self, q: &Vector8) -> f64 {
        self.center_of_mass(q).z * self.total_mass * self.gravity
    }

    /// Centre of mass of the whole robot (payload included) in the world (m).
    pub fn center_of_mass(&self, q: &Vector8) -> Vector3<f64> {
        let r = EulerTrig::new(q[3], q[4], q[5]).rotation();
        let k = self.body_kinematics(q[6], q[7]);
        let h: Vector3<f64> = (0..3).map(|i| k.c[i] * self.bodies[i].mass).sum();
        Vector3::new(q[0], q[1], q[2]) + r * h / self.total_mass
    }

    /// Forward dynamics: `q_dd = M^-1 (tau - C q_d - G)` for generalized forces `tau`.
    pub fn accelerations(
        &self,
        q: &Vector8,
        qd: &Vector8,
        tau: &Vector8,
    ) -> Result<Vector8, ModelError> {
        Ok(self.evaluate(q, qd)?.accelerations(tau))
    }
}

/// The attitude's trigonometry and frame maps `R`, `W`, computed once per state.
struct Attitude {
    trig: EulerTrig,
    r: Matrix3<f64>,
    w: Matrix3<f64>,
}

impl Attitude {
    fn new(q: &Vector8) -> Self {
        let trig = EulerTrig::new(q[3], q[4], q[5]);
        Self {
            trig,
            r: trig.rotation(),
            w: trig.rates_to_body(),
        }
    }
}

/// The dynamics evaluated at one state `(q, q_d)` ([`Dynamics::evaluate`]): forward dynamics
/// for any generalized force then costs one triangular solve, so the RK4 plant shares one
/// evaluation between the accelerometer reading at the end of a step and the first stage of
/// the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    mass: MassCholesky,
    coriolis: Vector8,
    gravity: Vector8,
    rates_to_body: Matrix3<f64>,
    /// `R_b`, `omega_b` and the arm's frames at the state.
    frames: StateFrames,
}

impl Evaluation {
    /// Storage for [`Dynamics::evaluate_into`] to fill (its numbers mean nothing before).
    pub(crate) fn unset() -> Self {
        let z3 = Vector3::zeros();
        Self {
            mass: MassCholesky::unset(),
            coriolis: Vector8::zeros(),
            gravity: Vector8::zeros(),
            rates_to_body: Matrix3::zeros(),
            frames: StateFrames {
                attitude: EulerTrig::new(0.0, 0.0, 0.0),
                rotation: Matrix3::zeros(),
                omega_b: z3,
                arm: ArmFrames {
                    r1: Matrix3::zeros(),
                    r2: Matrix3::zeros(),
                    j1: z3,
                    o2: z3,
                    a1: z3,
                    a2: z3,
                },
            },
        }
    }

    /// `R_b`, `omega_b` and the arm's frames at the evaluated state.
    pub fn frames(&self) -> &StateFrames {
        &self.frames
    }

    /// `C(q, q_d) q_d` (N, N m), dim 8.
    pub fn coriolis(&self) -> &Vector8 {
        &self.coriolis
    }

    /// `G(q)` (N, N m), dim 8.
    pub fn gravity(&self) -> &Vector8 {
        &self.gravity
    }

    /// `R_b` (body to world).
    pub fn rotation(&self) -> &Matrix3<f64> {
        &self.frames.rotation
    }

    /// `W(theta, phi)`: Euler rates to body angular velocity.
    pub fn rates_to_body(&self) -> &Matrix3<f64> {
        &self.rates_to_body
    }

    /// The body angular velocity `omega_b = W Phi_dot` (rad/s, body frame).
    pub fn body_angular_velocity(&self) -> &Vector3<f64> {
        &self.frames.omega_b
    }

    /// `q_dd = M^-1 (tau - C q_d - G)` for generalized forces `tau` (N, N m).
    pub fn accelerations(&self, tau: &Vector8) -> Vector8 {
        self.mass.solve(&(tau - self.coriolis - self.gravity))
    }
}
