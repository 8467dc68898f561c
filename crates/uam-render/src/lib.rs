//! # uam-render: off-screen videos of a uam run
//!
//! Renders a logged run of the aerial manipulator with wgpu, off-screen, and writes it as an
//! H.264 MP4 (openh264 + muxide) or as PNG frames. Works headless: any adapter wgpu finds
//! is used, a GPU if there is one, else Mesa's CPU drivers (Vulkan lavapipe or GL llvmpipe).
//!
//! **Architecture invariant:** this crate reads plain records ([`uam_model::record::Frame`],
//! [`uam_model::record::SceneLayout`]) and the URDF ([`uam_model::RobotModel`]) only; it never
//! sees a physics engine or a controller. Link poses follow from each frame's `q` and gripper
//! opening through [`uam_model::kinematics::link_poses`], so a saved run renders without
//! re-simulating. Nothing here leaks into the model: [`RenderError`] stays in this crate.
//!
//! ## What is drawn
//! - every URDF visual of the robot: box, cylinder (local z), capsule, sphere, in its material
//!   colour (grey hull, red/black rotor discs, orange arm, blue servos, green fingers), and
//!   mesh files (STL, OBJ, Collada) as the triangles the model read at load
//!   ([`uam_model::RobotModel::meshes`]), flat-shaded; a mesh without triangles there (a model
//!   built from texts) is skipped with a `log` warning, also listed by [`Renderer::warnings`];
//! - a checkered ground (0.5 m tiles, filtered per pixel so the horizon does not alias) at
//!   `SceneLayout::ground_z`, the stands and the payload (at the frame's payload pose, else
//!   its layout pose);
//! - rotor-thrust arrows (`frame.u[0..4]`, along body `+z` at each rotor) and a wind-force
//!   arrow (`frame.wind_force`, pointing at the body centre), scaled by [`ArrowScale`];
//! - a blob shadow under the drone, and the [`Overlay`] text in the top-left corner.
//!
//! Lighting is one directional light plus a sky/ground hemisphere ambient, in linear light
//! (gamma 2: the shader encodes with `sqrt` into an `Rgba8Unorm` target, which CPU
//! rasterizers store about twice as fast as an sRGB target); the depth buffer is 32-bit
//! float; MSAA is 1x or 4x. Translucent materials (the rotor discs) are blended after the
//! opaque objects, unsorted.
//!
//! ## Modules, one algorithm each
//! - [`mesh`]: triangle meshes of the primitives, mesh files, ground and arrows;
//! - `scene` (internal): the meshes of a robot and a layout, and their per-frame poses;
//! - [`camera`]: chase / fixed / side cameras and the view-projection;
//! - [`renderer`]: the wgpu pipeline, render to texture, readback;
//! - [`overlay`]: CPU text rasterization (ab_glyph, embedded DejaVu Sans);
//! - [`yuv`]: RGBA -> I420, BT.709 limited range;
//! - [`video`]: H.264 encoding and MP4 muxing; [`image`]: PNG frames;
//! - [`timeline`]: sampling a run at the video rate (also as it goes: [`VideoSampler`]);
//!   [`pipeline`]: [`render_video`] and [`render_sampled`], with encoding overlapped with
//!   rendering on a second thread and a stop check before every frame.
//!
//! ## Example
//! ```no_run
//! use uam_render::{CameraMode, Overlay, RenderConfig, VideoSink, render_video};
//! # fn run(frames: &[uam_model::record::Frame], layout: &uam_model::record::SceneLayout)
//! #     -> Result<(), Box<dyn std::error::Error>> {
//! let robot = uam_model::RobotModel::load(uam_model::bundled_robot_path())?;
//! let config = RenderConfig { camera: CameraMode::Chase, msaa: 1, ..RenderConfig::default() };
//! let stats = render_video(&robot, layout, frames, &config,
//!     &VideoSink::Mp4("run.mp4".into()),
//!     |f| Overlay::new([format!("t = {:.2} s", f.time), "dob-flc".to_string()]))?;
//! println!("{} frames in {:.1} s on {}", stats.frames, stats.wall.as_secs_f64(), stats.adapter);
//! # Ok(()) }
//! ```
//!
//! ## Speed (2 CPU cores, lavapipe, 1280 x 720)
//! Render + readback ~7 ms a frame at 1x MSAA, ~26 ms at 4x; RGBA -> I420 ~2 ms; H.264
//! ~5 ms (built with `nasm`; ~2.5x slower without). [`render_video`] overlaps encoding with
//! rendering: a 70 s run at 30 fps (2101 frames) takes ~25 s at 1x and ~64 s at 4x.
//! `cargo bench -p uam-render` and `cargo run --release -p uam-render --example preview`
//! measure them.
//!
//! ## Headless adapters
//! On a machine without a GPU install Mesa's CPU drivers (Debian):
//! `apt-get install mesa-vulkan-drivers libvulkan1` (Vulkan lavapipe, preferred) and/or
//! `libegl1 libegl-mesa0 libgl1-mesa-dri` (GL llvmpipe). `WGPU_BACKEND=vulkan|gl` picks one.
//! Without any, [`Renderer::new`] returns [`RenderError::NoAdapter`] naming these packages.
//! Set `XDG_RUNTIME_DIR` to silence a harmless Vulkan loader warning.

pub mod camera;
pub mod config;
pub mod error;
pub mod image;
pub mod mesh;
pub mod overlay;
pub mod pipeline;
pub mod renderer;
mod scene;
pub mod timeline;
pub mod video;
pub mod yuv;

pub use camera::{CameraMode, CameraPose};
pub use config::{ArrowScale, RenderConfig};
pub use error::{CPU_ADAPTER_PACKAGES, RenderError};
pub use image::{frame_file_name, write_png};
pub use overlay::Overlay;
pub use pipeline::{RenderStats, VideoSink, render_sampled, render_video};
pub use renderer::{BACKGROUND, FrameTimings, Renderer};
pub use timeline::{SampledRun, VideoSampler};
pub use video::{VideoStats, VideoWriter};
