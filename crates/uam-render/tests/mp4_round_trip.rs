//! An MP4 written by `VideoWriter` is a valid H.264 track: it holds exactly the frames pushed,
//! at the right size, and every sample decodes back to a picture close to what was pushed.
//! The file is read box by box (tkhd, avc1/avcC, stsz/stsc/stco) and decoded with openh264.

mod common;

use openh264::decoder::Decoder;
use openh264::formats::YUVSource;
use uam_render::yuv::I420;
use uam_render::{RenderError, VideoWriter};

const W: u32 = 320;
const H: u32 = 240;

/// Frame `k`: a gradient background with a coloured square moving right.
fn synthetic(k: usize) -> Vec<u8> {
    let mut rgba = vec![0u8; (W * H * 4) as usize];
    for y in 0..H as usize {
        for x in 0..W as usize {
            let i = (y * W as usize + x) * 4;
            let inside = (40 + 12 * k..100 + 12 * k).contains(&x) && (80..160).contains(&y);
            let p = if inside {
                [220, 40, 60, 255]
            } else {
                [
                    (x * 255 / W as usize) as u8,
                    (y * 255 / H as usize) as u8,
                    128,
                    255,
                ]
            };
            rgba[i..i + 4].copy_from_slice(&p);
        }
    }
    rgba
}

#[test]
fn an_mp4_of_n_frames_decodes_to_n_frames_of_the_right_size() {
    const N: usize = 17;
    let dir = std::env::temp_dir().join(format!("uam-render-mp4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("round_trip.mp4");

    let sources: Vec<Vec<u8>> = (0..N).map(synthetic).collect();
    let mut writer = VideoWriter::create(&path, W, H, 30.0).unwrap();
    for s in &sources {
        writer.push_rgba(s).unwrap();
    }
    let stats = writer.finish().unwrap();
    assert_eq!(stats.frames, N as u64);
    assert!((stats.duration_s - N as f64 / 30.0).abs() < 1e-9);

    let file = std::fs::read(&path).unwrap();
    let track = common::mp4::read_video_track(&file).unwrap();
    assert_eq!(track.sample_count, N as u32);
    assert_eq!(track.samples.len(), N);
    assert_eq!(track.tkhd_size, (W, H));
    assert_eq!(track.avc1_size, (W, H));
    assert!(!track.sps.is_empty() && !track.pps.is_empty());

    let mut decoder = Decoder::new().unwrap();
    let mut decoded = 0;
    let mut prefix: Vec<Vec<u8>> = track.sps.iter().chain(&track.pps).cloned().collect();
    for (k, sample) in track.samples.iter().enumerate() {
        let annex_b = common::mp4::to_annex_b(sample, track.nal_length_size, &prefix).unwrap();
        prefix.clear();
        let Some(yuv) = decoder.decode(&annex_b).unwrap() else {
            continue;
        };
        assert_eq!(yuv.dimensions(), (W as usize, H as usize), "frame {k}");
        // Compare luma with the source's own conversion (a lossy codec: mean error only).
        let mut expected = I420::new(W as usize, H as usize);
        expected.convert_from_rgba(&sources[decoded]);
        let (stride, _, _) = yuv.strides();
        let mut err = 0u64;
        for y in 0..H as usize {
            for x in 0..W as usize {
                let d =
                    i32::from(yuv.y()[y * stride + x]) - i32::from(expected.y[y * W as usize + x]);
                err += d.unsigned_abs() as u64;
            }
        }
        let mean = err as f64 / f64::from(W * H);
        assert!(mean < 4.0, "frame {k}: mean luma error {mean}");
        decoded += 1;
    }
    decoded += decoder.flush_remaining().unwrap().len();
    assert_eq!(decoded, N, "decoded frames");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn frames_of_the_wrong_size_and_empty_videos_are_errors() {
    let dir = std::env::temp_dir().join(format!("uam-render-mp4-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut writer = VideoWriter::create(dir.join("bad.mp4"), W, H, 30.0).unwrap();
    assert!(matches!(
        writer.push_rgba(&[0u8; 16]),
        Err(RenderError::InvalidInput { .. })
    ));
    assert!(matches!(
        writer.finish(),
        Err(RenderError::InvalidInput { .. })
    ));
    assert!(matches!(
        VideoWriter::create(dir.join("odd.mp4"), 321, 240, 30.0),
        Err(RenderError::InvalidConfig { field: "width", .. })
    ));
    assert!(matches!(
        VideoWriter::create(dir.join("no/such/dir/x.mp4"), W, H, 30.0),
        Err(RenderError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}
