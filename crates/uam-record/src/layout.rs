//! The viewer layout sent with every recording (as the application's default blueprint, so a
//! layout the user arranged stays theirs): the 3D scene beside tabs of plots, the event log
//! below, and the `sim_time` timeline selected. The 3D view's default eye frames the scene's
//! bounds (Rerun 0.36's Rust blueprint API does not set the eye), which is why the ground patch
//! covers only the stands and the origin with a margin; the world is logged z-up.

use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, Tabs, TextLogView, TimePanel,
    TimeSeriesView, Vertical,
};

use crate::entities::{EVENTS, PLOTS, SIM_TIME, WORLD};

/// One time-series view over `plots/<group>/**` (and any further groups).
fn plot(name: &str, groups: &[&str]) -> ContainerLike {
    TimeSeriesView::new(name)
        .with_origin(PLOTS)
        .with_contents(groups.iter().map(|g| format!("/{PLOTS}/{g}/**")))
        .into()
}

/// The default blueprint.
pub(crate) fn blueprint() -> Blueprint {
    let plots = Tabs::new([
        plot("q", &["q"]),
        plot("q_des", &["q_des"]),
        plot("task error", &["task_error"]),
        plot("inputs", &["u", "u_limit"]),
        plot("disturbance", &["disturbance"]),
        plot("measured", &["measured"]),
        TimeSeriesView::new("contact")
            .with_origin(PLOTS)
            .with_contents([
                format!("/{PLOTS}/contact_force"),
                format!("/{PLOTS}/saturated"),
            ])
            .into(),
    ]);
    let right = Vertical::new([
        plots.into(),
        TextLogView::new("events").with_origin(EVENTS).into(),
    ])
    .with_row_shares([3.0, 1.0]);
    let root = Horizontal::new([
        Spatial3DView::new("scene").with_origin(WORLD).into(),
        right.into(),
    ]);
    Blueprint::new(root)
        .with_auto_views(false)
        .with_time_panel(TimePanel::new().with_timeline(SIM_TIME))
}
