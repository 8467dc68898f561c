//! The largest value of every noise and std key of the onboard sensors and of the estimator
//! that models them, one constant per quantity, shared by every key that means it (the
//! mocap's, the GNSS's and the estimator's position stds alike). Each bound is far above any
//! real sensor of its kind, and low enough that squaring it (a covariance) or dividing it by a
//! control period stays a normal number: a key above it is not a worse sensor but a number
//! that overflows the filter. The reasons are in docs/scenes.md ("Physical bounds").

/// A gyro's white-noise density (rad/s/sqrt(Hz)): 500 times the ADIS16448's, 3 rad/s per
/// sample at 1 kHz.
pub const MAX_GYRO_NOISE_DENSITY: f64 = 0.1;
/// A gyro's bias random walk (rad/s^2/sqrt(Hz)): 5000 times the ADIS16448's.
pub const MAX_GYRO_RANDOM_WALK: f64 = 0.1;
/// A gyro bias's std (rad/s, about 57 deg/s): the worst MEMS gyros are specified at a few
/// deg/s.
pub const MAX_GYRO_BIAS_STD: f64 = 1.0;
/// An accelerometer's white-noise density (m/s^2/sqrt(Hz)): 250 times the ADIS16448's,
/// 32 m/s^2 per sample at 1 kHz.
pub const MAX_ACCEL_NOISE_DENSITY: f64 = 1.0;
/// An accelerometer's bias random walk (m/s^3/sqrt(Hz)): about 170 times the ADIS16448's.
pub const MAX_ACCEL_RANDOM_WALK: f64 = 1.0;
/// An accelerometer bias's std (m/s^2, about 1 g).
pub const MAX_ACCEL_BIAS_STD: f64 = 10.0;
/// An IMU's scale error (a fraction): at 1 the sensor reads twice the truth.
pub const MAX_SCALE_ERROR: f64 = 1.0;
/// A position's std (m): the mocap's, the GNSS's (a standalone receiver's is 1 to 10 m), the
/// estimator's initial one and its validity bound; larger than any scene's arena.
pub const MAX_POSITION_STD: f64 = 100.0;
/// A velocity's std (m/s): several times the fastest multirotor.
pub const MAX_VELOCITY_STD: f64 = 100.0;
/// An attitude's std (rad): the mocap's noise and the estimator's error are small rotation
/// vectors, a first-order model that no longer holds near 1 rad (57 deg).
pub const MAX_ATTITUDE_STD: f64 = 1.0;
/// A joint angle's error (rad): an encoder's step (a 6-bit encoder's is 0.098 rad) or its
/// noise std, and the estimator's encoder noise.
pub const MAX_JOINT_ANGLE_STD: f64 = 0.1;
/// A joint rate's std (rad/s): the arm's servos turn at under 10 rad/s.
pub const MAX_JOINT_RATE_STD: f64 = 100.0;
/// The encoder filter's white joint acceleration density (rad/s^2/sqrt(Hz)): 1000 times its
/// default.
pub const MAX_JOINT_ACCELERATION_DENSITY: f64 = 1000.0;
/// The wrist force sensor's noise std (N): a tenth of the largest set point a contact task
/// takes (100 N).
pub const MAX_FORCE_STD: f64 = 10.0;
/// The wrist sensor's torque noise or bias std (N m): the force bound at a 10 cm lever.
pub const MAX_TORQUE_STD: f64 = 1.0;
/// The wrist sensor's force bias random walk (N/sqrt(s)): a 10 N bias after 1 s.
pub const MAX_FORCE_BIAS_WALK: f64 = 10.0;
/// The wrist sensor's torque bias random walk (N m/sqrt(s)).
pub const MAX_TORQUE_BIAS_WALK: f64 = 1.0;
/// A magnetic field's length or a hard-iron bias (uT): the LIS3MDL's widest range, +-16
/// gauss; the Earth's field is 22 to 67 uT.
pub const MAX_MAGNETIC_FIELD: f64 = 1600.0;
/// The least length of a magnetometer's reference field (uT): a field shorter than this
/// (a twentieth of the Earth's weakest) observes no heading through any real sensor's noise.
pub const MIN_MAGNETIC_FIELD: f64 = 1.0;
/// A magnetometer's noise std (uT): twice the Earth's strongest field.
pub const MAX_MAGNETIC_NOISE_STD: f64 = 100.0;
/// A barometer bias's random walk (m/sqrt(s)): 10 m of drift in a second.
pub const MAX_BARO_BIAS_WALK: f64 = 10.0;
