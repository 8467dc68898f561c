//! A headless frame shows the scene: it is not blank, the quadrotor is drawn where the
//! renderer's view-projection puts it, and empty sky keeps the background colour.
//!
//! These tests need a graphics adapter. Without one they fail with the `NoAdapter` error that
//! names the Mesa packages to install; they never pass silently.

mod common;

use std::collections::HashSet;

use nalgebra::Vector3;
use uam_render::{BACKGROUND, CameraMode, Overlay, RenderConfig, RenderError, Renderer};

fn config(camera: CameraMode, msaa: u32) -> RenderConfig {
    RenderConfig {
        width: 640,
        height: 360,
        camera,
        msaa,
        ..RenderConfig::default()
    }
}

fn renderer(config: &RenderConfig) -> Renderer {
    let robot = common::robot();
    match Renderer::new(&robot, &common::layout(), config) {
        Ok(r) => r,
        Err(e) => panic!("cannot render headless: {e}"),
    }
}

fn pixel(rgba: &[u8], width: u32, [x, y]: [f64; 2]) -> [u8; 3] {
    let i = (y as usize * width as usize + x as usize) * 4;
    [rgba[i], rgba[i + 1], rgba[i + 2]]
}

fn close(a: [u8; 3], b: [u8; 3], tol: i32) -> bool {
    (0..3).all(|c| (i32::from(a[c]) - i32::from(b[c])).abs() <= tol)
}

#[test]
fn a_headless_frame_is_not_blank() {
    let robot = common::robot();
    for camera in [CameraMode::Chase, CameraMode::Fixed, CameraMode::Side] {
        for msaa in [1, 4] {
            let cfg = config(camera, msaa);
            let mut r = renderer(&cfg);
            let frame = common::hover_frame(&robot, 0.0);
            let rgba = r
                .render(&frame, &Overlay::new(["t = 0.00 s", "dob-flc"]))
                .unwrap();
            assert_eq!(rgba.len(), (cfg.width * cfg.height * 4) as usize);
            let distinct: HashSet<&[u8]> = rgba.chunks_exact(4).collect();
            assert!(
                distinct.len() > 200,
                "{camera:?} msaa {msaa}: only {} distinct colours on {}",
                distinct.len(),
                r.adapter_info()
            );
            let sky = rgba
                .chunks_exact(4)
                .filter(|p| close([p[0], p[1], p[2]], BACKGROUND, 1))
                .count();
            let n = (cfg.width * cfg.height) as usize;
            assert!(
                sky > n / 20 && sky < n * 19 / 20,
                "{camera:?}: {sky} of {n} sky pixels"
            );
            assert!(rgba.chunks_exact(4).all(|p| p[3] == 255), "opaque output");
        }
    }
}

#[test]
fn the_quadrotor_is_drawn_where_the_view_projection_puts_it() {
    let robot = common::robot();
    for msaa in [1, 4] {
        let cfg = config(CameraMode::Fixed, msaa);
        let mut r = renderer(&cfg);
        let hover = common::hover_frame(&robot, 0.0);
        let with_drone = r.render(&hover, &Overlay::none()).unwrap().to_vec();

        // Project the quadrotor's centre (the body frame origin) with the matrix itself.
        let vp = r.view_projection().expect("a frame was rendered");
        let c = vp * nalgebra::Vector4::new(hover.q[0], hover.q[1], hover.q[2], 1.0);
        let (x, y) = (c.x / c.w, c.y / c.w);
        assert!(
            c.w > 0.0 && x.abs() < 1.0 && y.abs() < 1.0,
            "centre in view: {c:?}"
        );
        let px = [
            (x + 1.0) * 0.5 * f64::from(cfg.width),
            (1.0 - y) * 0.5 * f64::from(cfg.height),
        ];
        assert_eq!(r.project(&Vector3::new(0.0, 0.0, 1.0)), Some(px));
        let centre = pixel(&with_drone, cfg.width, px);
        assert!(
            !close(centre, BACKGROUND, 8),
            "msaa {msaa}: pixel {px:?} is background {centre:?}"
        );

        // The same view with the drone far away: that pixel shows something else (the fixed
        // camera does not move).
        let away = common::frame_at(&robot, 0.1, [0.0, 60.0, 1.0], 0.0);
        let without = r.render(&away, &Overlay::none()).unwrap().to_vec();
        assert_eq!(r.view_projection(), Some(vp));
        let behind = pixel(&without, cfg.width, px);
        assert!(
            !close(centre, behind, 4),
            "msaa {msaa}: the drone's pixel {centre:?} equals the empty scene's {behind:?}"
        );

        // A point high above the scene, far from everything, is sky.
        let sky_px = r
            .project(&Vector3::new(0.0, 30.0, 40.0))
            .filter(|p| p[0] >= 0.0 && p[1] >= 0.0 && p[0] < 640.0 && p[1] < 360.0)
            .unwrap_or([f64::from(cfg.width) - 2.0, 1.0]);
        let sky = pixel(&with_drone, cfg.width, sky_px);
        assert!(
            close(sky, BACKGROUND, 1),
            "msaa {msaa}: sky {sky:?} at {sky_px:?}"
        );
        let corner = pixel(&with_drone, cfg.width, [f64::from(cfg.width) - 2.0, 1.0]);
        assert!(close(corner, BACKGROUND, 1), "top-right corner {corner:?}");
    }
}

#[test]
fn the_chase_camera_keeps_the_drone_in_the_middle() {
    let robot = common::robot();
    let cfg = config(CameraMode::Chase, 1);
    let mut r = renderer(&cfg);
    let frames = common::flight(&robot, 60, 2.0);
    for f in &frames {
        r.render(f, &Overlay::none()).unwrap();
        let p = r
            .project(&f.q.xyz())
            .expect("the drone is in front of the camera");
        assert!(
            (p[0] - 320.0).abs() < 160.0 && (p[1] - 180.0).abs() < 120.0,
            "t = {}: drone at pixel {p:?}",
            f.time
        );
    }
}

#[test]
fn widths_that_need_row_padding_read_back_correctly() {
    // 200 px * 4 B = 800 B per row: not a multiple of 256, so the copy is padded.
    let robot = common::robot();
    let cfg = RenderConfig {
        width: 200,
        height: 120,
        camera: CameraMode::Fixed,
        msaa: 1,
        ..RenderConfig::default()
    };
    let mut r = renderer(&cfg);
    let rgba = r
        .render(&common::hover_frame(&robot, 0.0), &Overlay::none())
        .unwrap();
    assert_eq!(rgba.len(), 200 * 120 * 4);
    // The sky is at the top of every row: no row is shifted by padding.
    for row in 0..5 {
        let first = pixel(rgba, 200, [0.0, row as f64]);
        let last = pixel(rgba, 200, [199.0, row as f64]);
        assert!(
            close(first, BACKGROUND, 1) && close(last, BACKGROUND, 1),
            "row {row}"
        );
    }
}

#[test]
fn bad_settings_are_rejected_before_touching_the_gpu() {
    let robot = common::robot();
    for (cfg, field) in [
        (
            RenderConfig {
                width: 641,
                ..RenderConfig::default()
            },
            "width",
        ),
        (
            RenderConfig {
                height: 8,
                ..RenderConfig::default()
            },
            "height",
        ),
        (
            RenderConfig {
                msaa: 2,
                ..RenderConfig::default()
            },
            "msaa",
        ),
        (
            RenderConfig {
                fps: 0.0,
                ..RenderConfig::default()
            },
            "fps",
        ),
    ] {
        match Renderer::new(&robot, &common::layout(), &cfg) {
            Err(RenderError::InvalidConfig { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: expected InvalidConfig, got {other:?}"),
        }
    }
}
