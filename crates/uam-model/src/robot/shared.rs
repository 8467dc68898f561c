//! One robot model per run, shared: the objects that keep the model (dynamics, plants,
//! trajectories, recorders, renderers) hold an `Arc<RobotModel>`. Their constructors take
//! anything [`SharedRobot`]: an `Arc` (or a reference to one) is shared, a plain
//! `&RobotModel` is copied once into a new `Arc`.

use std::sync::Arc;

use super::RobotModel;

/// A robot model to keep: an `Arc<RobotModel>` shared, or a `&RobotModel` copied.
pub trait SharedRobot {
    /// The model behind an `Arc`.
    fn shared(self) -> Arc<RobotModel>;
}

impl SharedRobot for Arc<RobotModel> {
    fn shared(self) -> Arc<RobotModel> {
        self
    }
}

impl SharedRobot for &Arc<RobotModel> {
    fn shared(self) -> Arc<RobotModel> {
        Arc::clone(self)
    }
}

impl SharedRobot for &RobotModel {
    fn shared(self) -> Arc<RobotModel> {
        Arc::new(self.clone())
    }
}
