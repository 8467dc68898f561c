//! The viewer layout sent with every recording (as the application's default blueprint, so a
//! layout the user arranged stays theirs): the 3D scene beside tabs of plots, the event log
//! below, and the `sim_time` timeline selected. The 3D view's default eye frames the scene's
//! bounds (Rerun 0.36's Rust blueprint API does not set the eye), which is why the ground patch
//! covers only the stands and the origin with a margin; the world is logged z-up.

use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, Tabs, TextLogView, TimePanel,
    TimeSeriesView, Vertical,
};

use crate::entities::{
    DISTURBANCE_TRUE_GROUP, ESTIMATE_GROUP, EVENTS, FORCE_GROUP, PLOTS, ROTOR_SPEED_GROUP,
    SIM_TIME, WORLD,
};

/// One time-series view over `plots/<group>/**` (and any further groups).
pub(crate) fn plot(name: &str, groups: &[&str]) -> ContainerLike {
    TimeSeriesView::new(name)
        .with_origin(PLOTS)
        .with_contents(groups.iter().map(|g| format!("/{PLOTS}/{g}/**")))
        .into()
}

/// The estimate's tabs: one per group of states, each state's error and bounds.
fn estimate_tabs() -> Vec<ContainerLike> {
    let groups: [(&str, [&str; 3]); 5] = [
        ("estimate position", ["x", "y", "z"]),
        ("estimate velocity", ["vx", "vy", "vz"]),
        ("estimate attitude", ["att_x", "att_y", "att_z"]),
        (
            "estimate gyro bias",
            ["gyro_bias_x", "gyro_bias_y", "gyro_bias_z"],
        ),
        (
            "estimate accel bias",
            ["accel_bias_x", "accel_bias_y", "accel_bias_z"],
        ),
    ];
    groups
        .iter()
        .map(|(name, states)| {
            let groups: Vec<String> = states
                .iter()
                .map(|s| format!("{ESTIMATE_GROUP}/{s}"))
                .collect();
            let groups: Vec<&str> = groups.iter().map(String::as_str).collect();
            plot(name, &groups)
        })
        .collect()
}

/// The default blueprint; with the estimate's and the rotor speeds' tabs where the recording
/// has them (`estimate`, `rotor_speeds`), and the true disturbance in the disturbance tab
/// (`disturbance_true`), and a contact task's force tab (`force`).
pub(crate) fn blueprint(
    estimate: bool,
    rotor_speeds: bool,
    disturbance_true: bool,
    force: bool,
) -> Blueprint {
    let disturbance: &[&str] = if disturbance_true {
        &["disturbance", DISTURBANCE_TRUE_GROUP]
    } else {
        &["disturbance"]
    };
    let mut tabs: Vec<ContainerLike> = vec![
        plot("q", &["q"]),
        plot("q_des", &["q_des"]),
        plot("task error", &["task_error"]),
        plot("inputs", &["u", "u_limit"]),
        plot("disturbance", disturbance),
        plot("measured", &["measured"]),
        TimeSeriesView::new("contact")
            .with_origin(PLOTS)
            .with_contents([
                format!("/{PLOTS}/contact_force"),
                format!("/{PLOTS}/saturated"),
            ])
            .into(),
    ];
    if estimate {
        tabs.extend(estimate_tabs());
    }
    if rotor_speeds {
        tabs.push(plot("rotor speeds", &[ROTOR_SPEED_GROUP]));
    }
    if force {
        tabs.push(plot("force", &[FORCE_GROUP]));
    }
    let plots = Tabs::new(tabs);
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
