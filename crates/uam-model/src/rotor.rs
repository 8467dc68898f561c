//! Rotor model (paper Eq. 23-29): thrust and drag torque from rotor speed, the body wrench of
//! four thrusts, its exact inverse (allocation), and the rotors' gyroscopic torque.
//!
//! Sign convention (resolving Eq. 28 against row 4 of Eq. 31, see `robot/aerial_manipulator.toml`):
//! rotor j spins with angular velocity `s_j Omega_j z_b` (`s_j = +1` counter-clockwise seen from
//! above). Its drag torque on the body is `-s_j K_Mj Omega_j^2 z_b` and its angular momentum
//! `s_j I_r Omega_j z_b`.

use nalgebra::{Matrix4, Vector3, Vector4};

use crate::motor::MotorParams;
use crate::robot_data::{RobotDataError, RotorsData};

/// One rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotor {
    /// Hub position in the body frame (m).
    pub position: Vector3<f64>,
    /// Thrust coefficient (N s^2 rad^-2).
    pub k_f: f64,
    /// Drag coefficient (N m s^2 rad^-2).
    pub k_m: f64,
    /// Spin direction: +1 counter-clockwise about +z_b, -1 clockwise.
    pub spin: f64,
}

impl Rotor {
    /// `gamma_j = K_Mj / K_Fj` (m): drag torque per newton of thrust.
    pub fn gamma(&self) -> f64 {
        self.k_m / self.k_f
    }

    /// Thrust (N) at rotor speed `omega` (rad/s), Eq. 23.
    pub fn thrust(&self, omega: f64) -> f64 {
        self.k_f * omega * omega
    }

    /// Rotor speed (rad/s) that gives `thrust` (N); negative thrusts map to 0.
    pub fn speed(&self, thrust: f64) -> f64 {
        (thrust.max(0.0) / self.k_f).sqrt()
    }

    /// Drag torque magnitude (N m) at rotor speed `omega`, Eq. 24.
    pub fn drag(&self, omega: f64) -> f64 {
        self.k_m * omega * omega
    }
}

/// The four rotors with their limits.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorSet {
    /// Rotors 1..4.
    pub rotors: [Rotor; 4],
    /// Names from the robot data file.
    pub names: [String; 4],
    /// Rotor inertia about the spin axis I_r (kg m^2).
    pub inertia: f64,
    /// Thrust range per rotor (N).
    pub thrust_min: f64,
    /// Thrust range per rotor (N).
    pub thrust_max: f64,
    /// The motors' speed dynamics (robot data `[rotors.dynamics]`), if given.
    pub dynamics: Option<MotorParams>,
    wrench: Matrix4<f64>,
    allocation: Matrix4<f64>,
}

impl RotorSet {
    /// Builds the rotor set after [`RotorsData::check`]; the error names the rotor or key.
    pub fn from_data(d: &RotorsData) -> Result<Self, RobotDataError> {
        d.check()?;
        let rotors: [Rotor; 4] = std::array::from_fn(|j| {
            let src = &d.rotor[j];
            Rotor {
                // `check` refused a rotor without a position.
                position: Vector3::from(src.position.unwrap_or_default()),
                k_f: src.k_f,
                k_m: src.k_m,
                spin: f64::from(src.spin),
            }
        });
        let mut wrench = Matrix4::zeros();
        for (j, r) in rotors.iter().enumerate() {
            // [T, tau_x, tau_y, tau_z] from F_j along +z_b at r_j: r x (F e_z) = (y F, -x F, 0).
            wrench[(0, j)] = 1.0;
            wrench[(1, j)] = r.position.y;
            wrench[(2, j)] = -r.position.x;
            wrench[(3, j)] = -r.spin * r.gamma();
        }
        let allocation = wrench.try_inverse().ok_or(RobotDataError::RotorLayout)?;
        Ok(Self {
            rotors,
            names: std::array::from_fn(|j| d.rotor[j].name.clone()),
            inertia: d.inertia,
            thrust_min: d.thrust_min,
            thrust_max: d.thrust_max,
            dynamics: d.dynamics.map(|m| MotorParams {
                time_constant_up: m.time_constant_up,
                time_constant_down: m.time_constant_down,
                speed_max: m.speed_max,
            }),
            wrench,
            allocation,
        })
    }

    /// The 4x4 map from thrusts `[F1..F4]` (N) to `[T, tau_x, tau_y, tau_z]` (N, N m, body
    /// frame): Eq. 25-28 with the spin convention of this module.
    pub fn wrench_matrix(&self) -> &Matrix4<f64> {
        &self.wrench
    }

    /// The exact inverse of [`Self::wrench_matrix`]: thrusts from a desired body wrench.
    pub fn allocation_matrix(&self) -> &Matrix4<f64> {
        &self.allocation
    }

    /// `[T, tau_x, tau_y, tau_z]` (N, N m, body frame) of thrusts `f` (N).
    pub fn wrench(&self, f: &Vector4<f64>) -> Vector4<f64> {
        self.wrench * f
    }

    /// Thrusts (N) that produce the body wrench `w = [T, tau_x, tau_y, tau_z]`.
    pub fn allocate(&self, w: &Vector4<f64>) -> Vector4<f64> {
        self.allocation * w
    }

    /// Mean distance of the rotor hubs from the body z axis (m): the paper's `d`.
    pub fn arm_length(&self) -> f64 {
        self.rotors
            .iter()
            .map(|r| r.position.xy().norm())
            .sum::<f64>()
            / 4.0
    }

    /// Rotor speeds (rad/s) for thrusts `f` (N).
    pub fn speeds(&self, f: &Vector4<f64>) -> Vector4<f64> {
        Vector4::from_fn(|j, _| self.rotors[j].speed(f[j]))
    }

    /// Net rotor angular momentum about z_b divided by I_r: `sum s_j Omega_j` (rad/s).
    /// Equals the paper's Omega_bar = Omega1 - Omega2 + Omega3 - Omega4 (Eq. 29).
    pub fn omega_bar(&self, f: &Vector4<f64>) -> f64 {
        (0..4)
            .map(|j| self.rotors[j].spin * self.rotors[j].speed(f[j]))
            .sum()
    }

    /// Gyroscopic torque of the spinning rotors on the body (N m, body frame) when the body turns
    /// at `omega_b` (rad/s, body frame): `-omega_b x (I_r Omega_bar z_b)`. Its x and y
    /// components are the `-I_r theta_dot Omega_bar` and `+I_r phi_dot Omega_bar` of Eq. 20-21.
    pub fn gyroscopic_torque(&self, omega_b: &Vector3<f64>, f: &Vector4<f64>) -> Vector3<f64> {
        Self::gyroscopic_torque_of(omega_b, self.angular_momentum(f))
    }

    /// The rotors' net angular momentum along z_b (kg m^2/s) at thrusts `f` (N):
    /// `I_r Omega_bar`.
    pub fn angular_momentum(&self, f: &Vector4<f64>) -> f64 {
        self.inertia * self.omega_bar(f)
    }

    /// [`Self::gyroscopic_torque`] from the rotors' angular momentum `h` along z_b
    /// (kg m^2/s, [`Self::angular_momentum`]): `-omega_b x (h z_b)` (N m, body frame).
    pub fn gyroscopic_torque_of(omega_b: &Vector3<f64>, h: f64) -> Vector3<f64> {
        Vector3::new(-omega_b.y * h, omega_b.x * h, 0.0)
    }
}
