//! Renders a synthetic 70 s flight (take-off, a pass by the stand, hover in wind) and reports
//! the speed of every stage: the 2100-frame, 1280x720, 30 fps case of the render budget.
//!
//! `cargo run --release -p uam-render --example preview -- OUT_DIR [SECONDS] [MSAA] [CAMERA]`
//! writes `OUT_DIR/preview_{chase,fixed,side}.png` and `OUT_DIR/preview.mp4`.

use std::path::PathBuf;

use nalgebra::{Vector3, Vector6};
use uam_model::record::{BoxItem, Frame, SceneLayout};
use uam_model::{RobotModel, Transform, Vector8};
use uam_render::{CameraMode, Overlay, RenderConfig, Renderer, VideoSink, render_video, write_png};

fn flight(robot: &RobotModel, seconds: f64) -> Vec<Frame> {
    let n = (seconds * 100.0) as usize + 1;
    let thrust = robot.total_mass() * robot.gravity / 4.0;
    (0..n)
        .map(|k| {
            let t = k as f64 / 100.0;
            let s = (t / seconds).clamp(0.0, 1.0);
            let x = 1.5 * (2.0 * std::f64::consts::PI * s).sin();
            let y = 1.0 - (2.0 * std::f64::consts::PI * s).cos();
            let z = 0.2 + 1.0 * (1.0 - (-t / 3.0).exp());
            let q = Vector8::from_column_slice(&[
                x,
                y,
                z,
                0.6 * (2.0 * std::f64::consts::PI * s).sin(),
                0.05 * (1.3 * t).sin(),
                0.04 * (0.9 * t).cos(),
                std::f64::consts::FRAC_PI_2 - 0.5 * (0.4 * t).sin().abs(),
                0.3 * (0.3 * t).sin(),
            ]);
            let wobble = 0.3 * (3.0 * t).sin();
            Frame {
                time: t,
                q,
                q_des: q,
                gripper: 0.01 * (1.0 + (0.5 * t).sin()),
                ee_position: Vector3::zeros(),
                ee_euler: Vector3::zeros(),
                ee_position_des: Vector3::zeros(),
                ee_euler_des: Vector3::zeros(),
                u: Vector6::new(
                    thrust + wobble,
                    thrust - wobble,
                    thrust + wobble,
                    thrust - wobble,
                    0.0,
                    0.0,
                ),
                disturbance: Vector8::zeros(),
                disturbance_true: None,
                wind_force: Vector3::new(0.0, 2.0 * (0.2 * t).sin().max(0.0), 0.0),
                payload: None,
                contact_force: Some(0.0),
                saturated: false,
                measured: Default::default(),
                onboard: None,
                rotor_speeds: None,
                force: None,
            }
        })
        .collect()
}

fn layout() -> SceneLayout {
    let b = |name: &str, p: [f64; 3], size: [f64; 3], color: [f32; 4]| BoxItem {
        name: name.into(),
        pose: Transform::from_xyz_rpy(p, [0.0; 3]),
        size,
        color,
    };
    SceneLayout {
        ground_z: 0.0,
        stands: vec![
            b(
                "stand_a",
                [0.0, 1.0, 0.4],
                [0.3, 0.3, 0.8],
                [0.55, 0.42, 0.30, 1.0],
            ),
            b(
                "stand_b",
                [2.5, -1.0, 0.4],
                [0.3, 0.3, 0.8],
                [0.40, 0.45, 0.55, 1.0],
            ),
        ],
        payload: Some(b(
            "payload",
            [0.0, 1.0, 0.82],
            [0.04; 3],
            [0.85, 0.15, 0.55, 1.0],
        )),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(args.next().unwrap_or_else(|| "target/preview".into()));
    let seconds: f64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(70.0);
    let msaa: u32 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(1);
    let camera: CameraMode = args
        .next()
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or_default();
    std::fs::create_dir_all(&out)?;
    let robot = RobotModel::load(uam_model::bundled_robot_path())?;
    let layout = layout();
    let frames = flight(&robot, seconds);

    for mode in [CameraMode::Chase, CameraMode::Fixed, CameraMode::Side] {
        let config = RenderConfig {
            camera: mode,
            msaa,
            ..RenderConfig::default()
        };
        let mut r = Renderer::new(&robot, &layout, &config)?;
        let f = &frames[frames.len() / 5];
        let rgba = r.render(
            f,
            &Overlay::new([format!("t = {:.2} s", f.time), "dob-flc".into()]),
        )?;
        write_png(
            out.join(format!("preview_{}.png", mode.name())),
            1280,
            720,
            rgba,
        )?;
    }

    let config = RenderConfig {
        camera,
        msaa,
        ..RenderConfig::default()
    };
    let stats = render_video(
        &robot,
        &layout,
        &frames,
        &config,
        &VideoSink::Mp4(out.join("preview.mp4")),
        |f| Overlay::new([format!("t = {:.2} s", f.time), "dob-flc".to_string()]),
    )?;
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3 / stats.frames as f64;
    println!("adapter        {}", stats.adapter);
    println!(
        "frames         {} ({:.1} s of video, msaa {msaa}, {})",
        stats.frames,
        stats.video_duration_s,
        camera.name()
    );
    println!(
        "wall           {:.2} s ({:.1} fps), setup {:.0} ms",
        stats.wall.as_secs_f64(),
        stats.fps(),
        stats.setup.as_secs_f64() * 1e3
    );
    println!("render         {:.2} ms/frame", ms(stats.render));
    println!("readback       {:.2} ms/frame", ms(stats.readback));
    println!("overlay        {:.2} ms/frame", ms(stats.overlay));
    println!("convert        {:.2} ms/frame (worker)", ms(stats.convert));
    println!("encode         {:.2} ms/frame (worker)", ms(stats.encode));
    println!("mux/write      {:.2} ms/frame (worker)", ms(stats.write));
    println!("wait (encoder) {:.2} ms/frame", ms(stats.wait_for_encoder));
    println!(
        "file           {} bytes",
        std::fs::metadata(out.join("preview.mp4"))?.len()
    );
    Ok(())
}
