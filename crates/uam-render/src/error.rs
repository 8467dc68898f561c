//! The one error type of the renderer and the video writer.

use std::path::PathBuf;

/// The Debian packages that give wgpu a CPU adapter when there is no GPU: Vulkan lavapipe
/// (`mesa-vulkan-drivers libvulkan1`) or GL llvmpipe through EGL (`libegl1 libegl-mesa0
/// libgl1-mesa-dri`).
pub const CPU_ADAPTER_PACKAGES: &str =
    "mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri";

/// Everything that can go wrong while rendering a run or writing its video.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No graphics adapter (GPU or CPU driver) was found.
    #[error(
        "no graphics adapter found ({detail}); install a GPU driver, or Mesa's CPU drivers \
         with `apt-get install {packages}` (Vulkan lavapipe or GL llvmpipe)"
    )]
    NoAdapter {
        /// What wgpu reported.
        detail: String,
        /// The Debian packages that provide a CPU adapter.
        packages: &'static str,
    },
    /// The adapter refused to create a device.
    #[error("the graphics adapter `{adapter}` refused a device: {detail}")]
    Device {
        /// The adapter's name and backend.
        adapter: String,
        /// What wgpu reported.
        detail: String,
    },
    /// A GPU operation (submission, buffer mapping, validation) failed.
    #[error("GPU operation `{operation}` failed: {detail}")]
    Gpu {
        /// Which operation.
        operation: &'static str,
        /// What wgpu reported.
        detail: String,
    },
    /// A render or video setting is out of range.
    #[error("invalid render setting `{field}`: {detail}")]
    InvalidConfig {
        /// The setting (`width`, `fps`, `msaa`, ...).
        field: &'static str,
        /// Why it is rejected.
        detail: String,
    },
    /// An input to a call does not fit (frame buffer of the wrong size, no frames, ...).
    #[error("invalid input `{what}`: {detail}")]
    InvalidInput {
        /// Which input.
        what: &'static str,
        /// Why it is rejected.
        detail: String,
    },
    /// Reading or writing a file failed.
    #[error("cannot read or write {}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The H.264 encoder failed.
    #[error("H.264 encoder: {0}")]
    Encode(String),
    /// The MP4 muxer failed.
    #[error("MP4 muxer ({path}): {detail}", path = path.display())]
    Mux {
        /// The video file.
        path: PathBuf,
        /// What the muxer reported.
        detail: String,
    },
    /// Writing a PNG failed.
    #[error("PNG {}: {detail}", path.display())]
    Png {
        /// The image file.
        path: PathBuf,
        /// What the PNG encoder reported.
        detail: String,
    },
    /// The caller's stop check asked to stop ([`crate::render_sampled`]); the video is not
    /// finished.
    #[error("{reason} after {frames} video frames")]
    Interrupted {
        /// The stop check's reason (e.g. "interrupted by SIGINT").
        reason: String,
        /// Video frames that reached the encoder.
        frames: u64,
    },
    /// The encoder thread of [`crate::render_video`] stopped unexpectedly.
    #[error("the video encoder thread stopped: {0}")]
    Worker(String),
}
