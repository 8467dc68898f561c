//! Scenes end to end in the physics engine: the payload is picked, carried and placed by
//! contact and friction alone, and the paper's scenario stays within every actuator limit.

mod common;

use uam_run::simulate::Overrides;

#[test]
fn calm_pick_and_place_lifts_holds_and_places_the_payload() {
    let (prep, out, _) = common::run_scene("pick_and_place_calm.toml", Overrides::default());
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    let p = out.payload;
    assert!(p.held, "{p:?}");
    let lift = p.lift_off_s.expect("lifted");
    assert!(lift > 5.0 && lift < 8.0, "lift-off at {lift} s");
    assert!(p.max_slip_mm.unwrap() < 2.0, "{p:?}");
    assert!(p.placement_error_mm.unwrap() < 5.0, "{p:?}");
    assert!(p.placed_s.is_some() && p.placed, "{p:?}");
    // a 150 g cube needs more than m g / (2 mu) = 0.92 N of grip; at a steady hold the two
    // fingers press with twice the servo's commanded grip force
    let f = p.mean_contact_force_n.unwrap();
    let grip = prep.scene.gripper.grip_force;
    assert!(
        (f - 2.0 * grip).abs() < 0.05 * 2.0 * grip,
        "contact force {f} N, grip {grip} N"
    );
}

#[test]
fn paper_scene_with_dob_flc_holds_the_payload_within_every_limit() {
    let (prep, out, _) = common::run_scene("paper.toml", Overrides::default());
    assert_eq!(prep.controller.kind.name(), "dob-flc");
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    assert!(out.payload.held, "{:?}", out.payload);
    assert!(out.payload.max_slip_mm.unwrap() < 2.0, "{:?}", out.payload);
    // far from the limits: the largest thrust and torques stay below 90 % of them
    let s = &out.stats;
    let l = prep.robot.input_limits();
    assert!(
        s.max_thrust <= 0.9 * l[0].1 && s.min_thrust >= l[0].0,
        "thrust {}..{} of {:?}",
        s.min_thrust,
        s.max_thrust,
        l[0]
    );
    assert!(
        s.max_tau1 <= 0.9 * l[4].1 && s.max_tau2 <= 0.9 * l[5].1,
        "{s:?}"
    );
    assert_eq!(s.saturated_steps, 0);
    // the end effector follows its 6-DOF path to within a centimetre (rms)
    let t = s.task_rms();
    assert!(t[0] < 0.01 && t[1] < 0.01 && t[2] < 0.01, "{t:?}");
    assert!(
        out.events
            .iter()
            .any(|e| e.kind == uam_model::record::EventKind::ActuatorLoss)
    );
}

#[test]
fn the_analytic_engine_runs_the_same_scene_with_a_mass_step_payload() {
    let o = Overrides {
        duration: Some(24.0),
        engine: None,
        ..Overrides::default()
    };
    let r = common::root();
    let path = r.join("scenes/pick_and_place_calm.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("engine = \"rapier\"", "engine = \"analytic\"");
    let tmp = std::env::temp_dir().join(format!("uam-analytic-{}.toml", std::process::id()));
    std::fs::write(&tmp, text).unwrap();
    let p = uam_run::simulate::prepare(&tmp, Some(&r.join("robot/aerial_manipulator.urdf")), &o)
        .unwrap();
    assert_eq!(p.scene.engine, uam_run::scene::EngineKind::Analytic);
    let out = uam_run::simulate::simulate(&p, &mut uam_sim::run_types::NoObserver).unwrap();
    assert!(out.stop.is_complete(), "{:?}", out.stop);
    assert!(
        out.payload.held && out.payload.placement_error_mm.unwrap() < 10.0,
        "{:?}",
        out.payload
    );
    // the analytic plant attaches the payload: it has no contact force to report
    assert_eq!(out.payload.mean_contact_force_n, None);
    std::fs::remove_file(tmp).ok();
}
