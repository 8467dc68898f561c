//! `render_video` turns a logged run into exactly one video frame per `1 / fps` of run time,
//! as an MP4 or as numbered PNG files, and reports where the time went.
//!
//! Needs a graphics adapter (fails with the `NoAdapter` error otherwise).

mod common;

use uam_render::{CameraMode, Overlay, RenderConfig, VideoSink, render_video};

fn small(camera: CameraMode) -> RenderConfig {
    RenderConfig {
        width: 320,
        height: 180,
        fps: 10.0,
        camera,
        msaa: 1,
        ..RenderConfig::default()
    }
}

#[test]
fn a_run_becomes_one_frame_per_video_period() {
    let robot = common::robot();
    // 1.5 s of frames logged at 100 Hz: 16 video frames at 10 fps (0.0 ... 1.5 s).
    let frames = common::flight(&robot, 151, 1.5);
    let dir = std::env::temp_dir().join(format!("uam-render-video-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mp4");
    let mut times = Vec::new();
    let stats = render_video(
        &robot,
        &common::layout(),
        &frames,
        &small(CameraMode::Chase),
        &VideoSink::Mp4(path.clone()),
        |f| {
            times.push(f.time);
            Overlay::new([format!("t = {:.2} s", f.time)])
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(stats.frames, 16);
    assert_eq!(times.len(), 16);
    for (k, t) in times.iter().enumerate() {
        assert!((t - k as f64 * 0.1).abs() < 1e-9);
    }
    assert!(!stats.adapter.is_empty());
    assert!(stats.render > std::time::Duration::ZERO && stats.encode > std::time::Duration::ZERO);
    let track = common::mp4::read_video_track(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(track.sample_count, 16);
    assert_eq!(track.avc1_size, (320, 180));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn frames_output_writes_numbered_pngs() {
    let robot = common::robot();
    let frames = common::flight(&robot, 11, 0.5);
    let dir = std::env::temp_dir().join(format!("uam-render-frames-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let stats = render_video(
        &robot,
        &common::layout(),
        &frames,
        &small(CameraMode::Side),
        &VideoSink::Frames(dir.clone()),
        |_| Overlay::none(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(stats.frames, 6);
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let expected: Vec<String> = (0..6).map(uam_render::frame_file_name).collect();
    assert_eq!(names, expected);
    assert_eq!(expected[0], "frame_00000.png");
    // Each PNG has the PNG signature and is not trivially small.
    let png = std::fs::read(dir.join(&expected[5])).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 2000);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_empty_run_is_an_error() {
    let robot = common::robot();
    let err = render_video(
        &robot,
        &common::layout(),
        &[],
        &small(CameraMode::Fixed),
        &VideoSink::Frames(std::env::temp_dir().join("uam-render-never")),
        |_| Overlay::none(),
    )
    .unwrap_err();
    assert!(matches!(
        err,
        uam_render::RenderError::InvalidInput { what: "frames", .. }
    ));
}
