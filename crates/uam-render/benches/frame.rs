//! One 1280x720 frame: render + readback (1x and 4x MSAA), and its video encode (RGBA ->
//! I420 + H.264, and the conversion alone).
//!
//! `cargo bench -p uam-render`. Needs a graphics adapter (lavapipe or llvmpipe on a CPU box).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector3, Vector6};
use uam_model::record::{BoxItem, Frame, SceneLayout};
use uam_model::{RobotModel, Transform, Vector8};
use uam_render::yuv::I420;
use uam_render::{CameraMode, Overlay, RenderConfig, Renderer, VideoWriter};

fn frame(robot: &RobotModel, k: usize) -> Frame {
    let s = k as f64 * 0.01;
    let q = Vector8::from_column_slice(&[
        0.3 * s.sin(),
        0.2 * s,
        1.0 + 0.1 * s,
        0.2 * s,
        0.02,
        -0.03,
        std::f64::consts::FRAC_PI_2,
        0.1,
    ]);
    let thrust = robot.total_mass() * robot.gravity / 4.0;
    Frame {
        time: k as f64 / 30.0,
        q,
        q_des: q,
        gripper: 0.01,
        ee_position: Vector3::zeros(),
        ee_euler: Vector3::zeros(),
        ee_position_des: Vector3::zeros(),
        ee_euler_des: Vector3::zeros(),
        u: Vector6::new(thrust, thrust * 1.1, thrust, thrust * 0.9, 0.0, 0.0),
        disturbance: Vector8::zeros(),
        disturbance_true: None,
        wind_force: Vector3::new(0.0, 1.2, 0.0),
        payload: None,
        contact_force: Some(0.0),
        saturated: false,
        measured: Default::default(),
        onboard: None,
        rotor_speeds: None,
        force: None,
    }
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
                [1.5, 0.0, 0.25],
                [0.3, 0.3, 0.5],
                [0.55, 0.42, 0.3, 1.0],
            ),
            b(
                "stand_b",
                [-1.0, 1.5, 0.25],
                [0.3, 0.3, 0.5],
                [0.45, 0.45, 0.5, 1.0],
            ),
        ],
        payload: Some(b(
            "payload",
            [1.5, 0.0, 0.52],
            [0.04; 3],
            [0.85, 0.15, 0.55, 1.0],
        )),
    }
}

fn bench(c: &mut Criterion) {
    let robot = RobotModel::load(uam_model::bundled_robot_path()).expect("bundled robot");
    let layout = layout();
    let overlay = Overlay::new(["t = 12.34 s", "dob-flc"]);
    let mut rendered = Vec::new();
    for msaa in [1, 4] {
        let config = RenderConfig {
            camera: CameraMode::Chase,
            msaa,
            ..RenderConfig::default()
        };
        let mut r = match Renderer::new(&robot, &layout, &config) {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
        eprintln!("adapter: {}", r.adapter_info());
        let mut k = 0;
        c.bench_function(&format!("render+readback 1280x720 msaa{msaa}"), |b| {
            b.iter(|| {
                k += 1;
                black_box(r.render(&frame(&robot, k), &overlay).expect("render").len())
            })
        });
        if msaa == 4 {
            for k in 0..30 {
                rendered.push(
                    r.render(&frame(&robot, 10 * k), &overlay)
                        .expect("render")
                        .to_vec(),
                );
            }
        }
    }

    let mut yuv = I420::new(1280, 720);
    c.bench_function("rgba->i420 1280x720", |b| {
        b.iter(|| yuv.convert_from_rgba(black_box(&rendered[0])))
    });

    let path = std::env::temp_dir().join(format!("uam-render-bench-{}.mp4", std::process::id()));
    let mut writer = VideoWriter::create(&path, 1280, 720, 30.0).expect("video");
    let mut k = 0;
    c.bench_function("encode 1280x720 (i420 + h264 + mux)", |b| {
        b.iter(|| {
            k += 1;
            writer
                .push_rgba(&rendered[k % rendered.len()])
                .expect("encode")
        })
    });
    drop(writer);
    let _ = std::fs::remove_file(&path);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
