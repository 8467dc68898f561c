//! The off-screen wgpu renderer: one frame of a run to RGBA8 pixels.
//!
//! Pipeline per frame: camera update -> per-object instance data (poses from the frame's `q`
//! and gripper opening) -> one render pass (depth test, opaque objects, then blended ones,
//! optionally 4x MSAA resolved into a single-sample texture) -> copy to a mappable buffer ->
//! map and strip the row padding -> text overlay on the CPU.

use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

use nalgebra::{Matrix4, Vector3, Vector4};
use uam_model::record::{Frame, SceneLayout};
use uam_model::{RobotModel, SharedRobot};
use wgpu::util::DeviceExt;

use crate::camera::{Camera, CameraPose};
use crate::config::RenderConfig;
use crate::error::{CPU_ADAPTER_PACKAGES, RenderError};
use crate::mesh::Vertex;
use crate::overlay::{Overlay, TextPainter};
use crate::scene::{GROUND_COLORS, GROUND_TILE, Instance, Pass, SceneModel, to_linear};

/// Background (sky) colour, sRGB 8-bit: what an empty pixel reads back as.
pub const BACKGROUND: [u8; 3] = [168, 200, 232];
/// Colour target format. Not sRGB: the shaders encode gamma themselves (CPU rasterizers
/// store to sRGB targets at about half speed).
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Time spent in each stage of [`Renderer::render`], summed over the frames rendered.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameTimings {
    /// Frames rendered.
    pub frames: u64,
    /// Scene update, command recording, submission and waiting for the GPU to finish.
    pub render: Duration,
    /// Copying the mapped pixels out (row padding removed).
    pub readback: Duration,
    /// Drawing the text overlay.
    pub overlay: Duration,
}

#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light_dir: [f32; 4],
    sky: [f32; 4],
    ground: [f32; 4],
    ground_a: [f32; 4],
    ground_b: [f32; 4],
    ground_tile: [f32; 4],
}

/// Renders frames of a run off-screen; see the crate docs.
pub struct Renderer {
    config: RenderConfig,
    robot: Arc<RobotModel>,
    scene: SceneModel,
    camera: Camera,
    adapter_info: wgpu::AdapterInfo,
    device: wgpu::Device,
    queue: wgpu::Queue,
    /// The pipelines of [`Pass::Opaque`], [`Pass::Ground`], [`Pass::Blended`].
    pipelines: [wgpu::RenderPipeline; 3],
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    instances: wgpu::Buffer,
    msaa_view: Option<wgpu::TextureView>,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
    pixels: Vec<u8>,
    painter: TextPainter,
    scratch: Vec<Option<Instance>>,
    packed: Vec<Instance>,
    last_pose: Option<CameraPose>,
    timings: FrameTimings,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("config", &self.config)
            .field("adapter", &self.adapter_info())
            .finish_non_exhaustive()
    }
}

impl Renderer {
    /// Sets up the GPU (any adapter wgpu finds: a GPU, else Mesa's lavapipe or llvmpipe;
    /// `WGPU_BACKEND`, `WGPU_ADAPTER_NAME` and `WGPU_POWER_PREF` are honoured) and uploads the
    /// meshes of `robot`'s URDF visuals and of `layout`.
    ///
    /// Errors: [`RenderError::InvalidConfig`] for a bad `config`, [`RenderError::NoAdapter`]
    /// (naming the Debian packages that provide a CPU adapter) when no adapter exists,
    /// [`RenderError::Device`] when the adapter refuses a device.
    pub fn new(
        robot: impl SharedRobot,
        layout: &SceneLayout,
        config: &RenderConfig,
    ) -> Result<Renderer, RenderError> {
        config.validate()?;
        let robot = robot.shared();
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
            &instance, None,
        ))
        .map_err(|e| RenderError::NoAdapter {
            detail: e.to_string(),
            packages: CPU_ADAPTER_PACKAGES,
        })?;
        let adapter_info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("uam-render"),
            required_features: wgpu::Features::empty(),
            required_limits:
                wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device {
            adapter: describe(&adapter_info),
            detail: e.to_string(),
        })?;

        let scene = SceneModel::new(&robot, layout, config.arrows);
        let camera = Camera::new(config.camera, config.aspect(), scene.bounds.clone());

        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("uam-render shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bind_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("uam-render"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let pipelines = [Pass::Opaque, Pass::Ground, Pass::Blended]
            .map(|pass| pipeline(&device, &layout, &shader, config.msaa, pass));

        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&scene.mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("indices"),
            contents: bytemuck::cast_slice(&scene.mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let instances = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("instances"),
            size: (std::mem::size_of::<Instance>() * scene.objects.len().max(1)) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });

        let size = wgpu::Extent3d {
            width: config.width,
            height: config.height,
            depth_or_array_layers: 1,
        };
        let target = |label, samples, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let resolve = target(
            "color",
            1,
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let resolve_view = resolve.create_view(&wgpu::TextureViewDescriptor::default());
        let msaa_view = (config.msaa > 1).then(|| {
            target(
                "color msaa",
                config.msaa,
                COLOR_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth_view = target(
            "depth",
            config.msaa,
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&wgpu::TextureViewDescriptor::default());

        let padded_row = (config.width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row) * u64::from(config.height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let painter = TextPainter::new(config.height).ok_or_else(|| RenderError::InvalidInput {
            what: "font",
            detail: "the embedded DejaVu Sans font does not parse".into(),
        })?;

        Ok(Renderer {
            config: config.clone(),
            robot,
            scene,
            camera,
            adapter_info,
            device,
            queue,
            pipelines,
            globals,
            bind_group,
            vertices,
            indices,
            instances,
            msaa_view,
            resolve,
            resolve_view,
            depth_view,
            readback,
            padded_row,
            pixels: vec![0; config.width as usize * config.height as usize * 4],
            painter,
            scratch: Vec::new(),
            packed: Vec::new(),
            last_pose: None,
            timings: FrameTimings::default(),
        })
    }

    /// Renders `frame` with `overlay` and returns its pixels: RGBA8, sRGB, rows top to bottom,
    /// `width * height * 4` bytes, no padding. The camera's follow filters advance by the
    /// frame's time, so render the frames of a run in time order.
    pub fn render(&mut self, frame: &Frame, overlay: &Overlay) -> Result<&[u8], RenderError> {
        let mut pixels = std::mem::take(&mut self.pixels);
        let result = self.render_into(frame, overlay, &mut pixels);
        self.pixels = pixels;
        result.map(|()| self.pixels.as_slice())
    }

    /// Like [`Renderer::render`], writing the pixels into `out` (resized to
    /// `width * height * 4`).
    pub fn render_into(
        &mut self,
        frame: &Frame,
        overlay: &Overlay,
        out: &mut Vec<u8>,
    ) -> Result<(), RenderError> {
        let t0 = Instant::now();
        self.draw(frame)?;
        let slice = self.readback.slice(..);
        let (tx, rx) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            // The receiver waits below; a send error only means it gave up.
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| gpu("poll", e))?;
        rx.recv()
            .map_err(|e| gpu("map readback buffer", e))?
            .map_err(|e| gpu("map readback buffer", e))?;
        let t1 = Instant::now();
        {
            let view = slice
                .get_mapped_range()
                .map_err(|e| gpu("read mapped buffer", e))?;
            let row = self.config.width as usize * 4;
            let height = self.config.height as usize;
            out.resize(row * height, 0);
            if self.padded_row as usize == row {
                out.copy_from_slice(&view[..row * height]);
            } else {
                for (dst, src) in out
                    .chunks_exact_mut(row)
                    .zip(view.chunks(self.padded_row as usize))
                {
                    dst.copy_from_slice(&src[..row]);
                }
            }
        }
        self.readback.unmap();
        let t2 = Instant::now();
        self.painter.draw(
            overlay,
            out,
            self.config.width as usize,
            self.config.height as usize,
        );
        let t3 = Instant::now();
        self.timings.frames += 1;
        self.timings.render += t1 - t0;
        self.timings.readback += t2 - t1;
        self.timings.overlay += t3 - t2;
        Ok(())
    }

    /// Records and submits the draw of `frame` and the copy into the readback buffer.
    fn draw(&mut self, frame: &Frame) -> Result<(), RenderError> {
        let pose = self.camera.update(frame.time, frame.q.xyz(), frame.q[3]);
        let vp = pose.view_projection(self.config.aspect());
        self.last_pose = Some(pose);
        let light = Vector3::from(LIGHT_DIR).normalize();
        let globals = Globals {
            view_proj: to_f32(&vp),
            light_dir: [light.x as f32, light.y as f32, light.z as f32, DIFFUSE],
            sky: [SKY[0], SKY[1], SKY[2], 0.0],
            ground: [AMBIENT_GROUND[0], AMBIENT_GROUND[1], AMBIENT_GROUND[2], 0.0],
            ground_a: lit_ground(GROUND_COLORS[0], &light),
            ground_b: lit_ground(GROUND_COLORS[1], &light),
            ground_tile: [GROUND_TILE as f32, 0.0, 0.0, 0.0],
        };
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        let mut scratch = std::mem::take(&mut self.scratch);
        self.scene.instances(&self.robot, frame, &mut scratch);
        self.packed.clear();
        self.packed.extend(scratch.iter().map(|i| {
            i.unwrap_or(Instance {
                model: [[0.0; 4]; 4],
                tint: [0.0; 4],
            })
        }));
        self.queue
            .write_buffer(&self.instances, 0, bytemuck::cast_slice(&self.packed));

        let bg = BACKGROUND.map(|c| f64::from(c) / 255.0);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let (view, resolve_target) = match &self.msaa_view {
                Some(msaa) => (msaa, Some(&self.resolve_view)),
                None => (&self.resolve_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: bg[0],
                            g: bg[1],
                            b: bg[2],
                            a: 1.0,
                        }),
                        store: if resolve_target.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_vertex_buffer(1, self.instances.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            let mut current = None;
            for (k, (object, inst)) in self.scene.objects.iter().zip(&scratch).enumerate() {
                if inst.is_none() {
                    continue;
                }
                if current != Some(object.pass) {
                    pass.set_pipeline(&self.pipelines[object.pass as usize]);
                    current = Some(object.pass);
                }
                let range = object.first_index..object.first_index + object.index_count;
                pass.draw_indexed(range, 0, k as u32..k as u32 + 1);
            }
        }
        self.scratch = scratch;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d {
                width: self.config.width,
                height: self.config.height,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// The view-projection matrix (world, m -> wgpu clip space, depth in `[0, 1]`) of the last
    /// rendered frame; `None` before the first. See [`Renderer::project`].
    pub fn view_projection(&self) -> Option<Matrix4<f64>> {
        self.last_pose
            .map(|p| p.view_projection(self.config.aspect()))
    }

    /// The camera pose of the last rendered frame.
    pub fn camera_pose(&self) -> Option<CameraPose> {
        self.last_pose
    }

    /// Where the world point `p` (m) appears in the last rendered frame: pixel coordinates
    /// `(column, row)` from the top-left corner (pixel centres at `k + 0.5`), or `None` if it
    /// is behind the camera, outside the depth range, or nothing was rendered yet.
    pub fn project(&self, p: &Vector3<f64>) -> Option<[f64; 2]> {
        let c = self.view_projection()? * Vector4::new(p.x, p.y, p.z, 1.0);
        if c.w <= 0.0 {
            return None;
        }
        let (x, y, z) = (c.x / c.w, c.y / c.w, c.z / c.w);
        if !(0.0..=1.0).contains(&z) {
            return None;
        }
        Some([
            (x + 1.0) * 0.5 * f64::from(self.config.width),
            (1.0 - y) * 0.5 * f64::from(self.config.height),
        ])
    }

    /// Makes the fixed camera frame `points` (m, world) too, e.g. the drone's whole path.
    pub fn frame_points(&mut self, points: impl IntoIterator<Item = Vector3<f64>>) {
        self.camera.frame_points(points);
    }

    /// Restarts the camera's follow filters (the next frame is filmed from its ideal pose).
    pub fn reset_camera(&mut self) {
        self.camera.reset();
    }

    /// The adapter in words: name, backend and device type, e.g.
    /// `"llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)"`.
    pub fn adapter_info(&self) -> String {
        describe(&self.adapter_info)
    }

    /// The settings.
    pub fn config(&self) -> &RenderConfig {
        &self.config
    }

    /// What could not be drawn (URDF `mesh` visuals are skipped), one sentence each.
    pub fn warnings(&self) -> &[String] {
        &self.scene.warnings
    }

    /// Time spent per stage so far.
    pub fn timings(&self) -> FrameTimings {
        self.timings
    }
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    samples: u32,
    pass: Pass,
) -> wgpu::RenderPipeline {
    let blend = pass == Pass::Blended;
    let vertex_attrs = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x4
    ];
    let instance_attrs = wgpu::vertex_attr_array![
        3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4
    ];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(match pass {
            Pass::Ground => "ground",
            Pass::Opaque => "opaque",
            Pass::Blended => "blended",
        }),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(if pass == Pass::Ground {
                "vs_ground"
            } else {
                "vs_main"
            }),
            compilation_options: Default::default(),
            buffers: &[
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &vertex_attrs,
                }),
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Instance>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &instance_attrs,
                }),
            ],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            // The ground is drawn after the opaque objects and tests against them, but writes
            // no depth: on a CPU rasterizer that saves ~20% of its cost.
            depth_write_enabled: Some(pass == Pass::Opaque),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some(if pass == Pass::Ground {
                "fs_ground"
            } else {
                "fs_main"
            }),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: Some(if blend {
                    wgpu::BlendState::ALPHA_BLENDING
                } else {
                    wgpu::BlendState::REPLACE
                }),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Direction towards the light (world, normalized when used).
const LIGHT_DIR: [f64; 3] = [0.35, -0.45, 0.82];
/// Strength of the directional (diffuse) light.
const DIFFUSE: f32 = 0.75;
/// Hemisphere ambient colour for upward normals (linear).
const SKY: [f32; 3] = [0.42, 0.46, 0.52];
/// Hemisphere ambient colour for downward normals (linear).
const AMBIENT_GROUND: [f32; 3] = [0.22, 0.21, 0.20];

/// A ground colour (sRGB) lit as `shade()` in the shader lights an upward normal, encoded.
fn lit_ground(srgb: [f32; 4], light: &Vector3<f64>) -> [f32; 4] {
    let c = to_linear(srgb);
    let diffuse = light.z.max(0.0) as f32;
    // The hemisphere ambient for n = +z is the sky colour.
    let lit = |k: usize| (c[k] * (SKY[k] + DIFFUSE * diffuse)).clamp(0.0, 1.0).sqrt();
    [lit(0), lit(1), lit(2), 1.0]
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
}

fn gpu(operation: &'static str, e: impl std::fmt::Display) -> RenderError {
    RenderError::Gpu {
        operation,
        detail: e.to_string(),
    }
}

fn to_f32(m: &Matrix4<f64>) -> [[f32; 4]; 4] {
    let mut out = [[0.0f32; 4]; 4];
    for c in 0..4 {
        for r in 0..4 {
            out[c][r] = m[(r, c)] as f32;
        }
    }
    out
}
