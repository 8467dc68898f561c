//! PX4's EKF2 as a second estimator (cargo feature `px4-ekf2`, `[estimator] type =
//! "px4-ekf2"`): the frame adapter ([`frames`]), the GNSS fixes' geodetic conversion
//! ([`geodetic`]) and the estimator ([`ekf2`]).

pub mod ekf2;
pub mod frames;
pub mod geodetic;

pub use self::ekf2::{Px4Ekf2, Px4Sensors};
