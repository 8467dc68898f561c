//! A minimal MP4 reader for tests: the first video track's size, its H.264 parameter sets and
//! its samples, straight from the boxes (moov/trak/tkhd, stsd/avc1/avcC, stsz, stsc, stco).

/// What the test checks in an MP4.
#[derive(Debug)]
pub struct VideoTrack {
    /// tkhd width and height (pixels, integer part of the 16.16 values).
    pub tkhd_size: (u32, u32),
    /// avc1 sample entry width and height (pixels).
    pub avc1_size: (u32, u32),
    /// Sample count from stsz.
    pub sample_count: u32,
    /// Sequence and picture parameter sets from avcC.
    pub sps: Vec<Vec<u8>>,
    /// Picture parameter sets.
    pub pps: Vec<Vec<u8>>,
    /// NAL length field size (bytes).
    pub nal_length_size: usize,
    /// Each sample's bytes (length-prefixed NAL units).
    pub samples: Vec<Vec<u8>>,
}

fn be32(b: &[u8], at: usize) -> Result<u32, String> {
    b.get(at..at + 4)
        .map(|s| u32::from_be_bytes([s[0], s[1], s[2], s[3]]))
        .ok_or_else(|| format!("truncated at {at}"))
}

fn be16(b: &[u8], at: usize) -> Result<u16, String> {
    b.get(at..at + 2)
        .map(|s| u16::from_be_bytes([s[0], s[1]]))
        .ok_or_else(|| format!("truncated at {at}"))
}

/// Boxes as (type, payload).
type Boxes<'a> = Vec<([u8; 4], &'a [u8])>;

/// The child boxes of `data`.
fn boxes(data: &[u8]) -> Result<Boxes<'_>, String> {
    let mut out = Vec::new();
    let mut at = 0;
    while at + 8 <= data.len() {
        let size32 = be32(data, at)? as usize;
        let kind: [u8; 4] = data[at + 4..at + 8].try_into().map_err(|_| "type")?;
        let (header, size) = match size32 {
            1 => {
                let hi = be32(data, at + 8)? as u64;
                let lo = be32(data, at + 12)? as u64;
                (16, ((hi << 32) | lo) as usize)
            }
            0 => (8, data.len() - at),
            s => (8, s),
        };
        if size < header || at + size > data.len() {
            return Err(format!("box {:?} overruns", String::from_utf8_lossy(&kind)));
        }
        out.push((kind, &data[at + header..at + size]));
        at += size;
    }
    Ok(out)
}

fn child<'a>(data: &'a [u8], kind: &[u8; 4]) -> Result<&'a [u8], String> {
    boxes(data)?
        .into_iter()
        .find(|(k, _)| k == kind)
        .map(|(_, p)| p)
        .ok_or_else(|| format!("no {} box", String::from_utf8_lossy(kind)))
}

/// Reads the first track whose handler is `vide`.
pub fn read_video_track(file: &[u8]) -> Result<VideoTrack, String> {
    let moov = child(file, b"moov")?;
    let trak = boxes(moov)?
        .into_iter()
        .filter(|(k, _)| k == b"trak")
        .map(|(_, p)| p)
        .find(|t| {
            child(t, b"mdia")
                .and_then(|m| child(m, b"hdlr"))
                .map(|h| h.get(8..12) == Some(b"vide"))
                .unwrap_or(false)
        })
        .ok_or("no video track")?;

    let tkhd = child(trak, b"tkhd")?;
    let off = if tkhd[0] == 1 { 88 } else { 76 };
    let tkhd_size = (be32(tkhd, off)? >> 16, be32(tkhd, off + 4)? >> 16);

    let stbl = child(child(child(trak, b"mdia")?, b"minf")?, b"stbl")?;
    let stsd = child(stbl, b"stsd")?;
    // stsd: version/flags, entry count, then sample entries.
    let entries = boxes(&stsd[8..])?;
    let (kind, avc1) = entries.first().ok_or("empty stsd")?;
    if kind != b"avc1" {
        return Err(format!(
            "sample entry {:?}, not avc1",
            String::from_utf8_lossy(kind)
        ));
    }
    // VisualSampleEntry: 6 reserved + 2 index + 16 predefined/reserved, then width, height.
    let avc1_size = (u32::from(be16(avc1, 24)?), u32::from(be16(avc1, 26)?));
    let avcc = child(&avc1[78..], b"avcC")?;
    let nal_length_size = usize::from(avcc[4] & 3) + 1;
    // avcC: version, profile, compatibility, level, length size, SPS count at byte 5.
    let mut at = 5;
    let mut sps = Vec::new();
    let count = avcc[at] & 0x1f;
    for _ in 0..count {
        let len = usize::from(be16(avcc, at + 1)?);
        sps.push(
            avcc.get(at + 3..at + 3 + len)
                .ok_or("SPS overruns")?
                .to_vec(),
        );
        at += 2 + len;
    }
    // The PPS count follows the last SPS, at `at + 1`.
    let mut at = at + 1;
    let mut pps = Vec::new();
    let count = *avcc.get(at).ok_or("no PPS count")?;
    at += 1;
    for _ in 0..count {
        let len = usize::from(be16(avcc, at)?);
        pps.push(
            avcc.get(at + 2..at + 2 + len)
                .ok_or("PPS overruns")?
                .to_vec(),
        );
        at += 2 + len;
    }

    let stsz = child(stbl, b"stsz")?;
    let uniform = be32(stsz, 4)?;
    let sample_count = be32(stsz, 8)?;
    let sizes: Vec<u32> = (0..sample_count as usize)
        .map(|i| {
            if uniform != 0 {
                Ok(uniform)
            } else {
                be32(stsz, 12 + 4 * i)
            }
        })
        .collect::<Result<_, _>>()?;

    let chunk_offsets: Vec<u64> = match child(stbl, b"stco") {
        Ok(stco) => (0..be32(stco, 4)? as usize)
            .map(|i| be32(stco, 8 + 4 * i).map(u64::from))
            .collect::<Result<_, _>>()?,
        Err(_) => {
            let co64 = child(stbl, b"co64")?;
            (0..be32(co64, 4)? as usize)
                .map(|i| {
                    Ok((u64::from(be32(co64, 8 + 8 * i)?) << 32)
                        | u64::from(be32(co64, 12 + 8 * i)?))
                })
                .collect::<Result<_, String>>()?
        }
    };
    let stsc = child(stbl, b"stsc")?;
    let runs: Vec<(u32, u32)> = (0..be32(stsc, 4)? as usize)
        .map(|i| Ok((be32(stsc, 8 + 12 * i)?, be32(stsc, 12 + 12 * i)?)))
        .collect::<Result<_, String>>()?;

    let mut samples = Vec::new();
    let mut next = 0usize;
    for (c, &offset) in chunk_offsets.iter().enumerate() {
        let chunk = c as u32 + 1;
        let per_chunk = runs
            .iter()
            .rev()
            .find(|(first, _)| *first <= chunk)
            .map(|(_, n)| *n)
            .ok_or("chunk without stsc entry")?;
        let mut pos = offset as usize;
        for _ in 0..per_chunk {
            let size = *sizes
                .get(next)
                .ok_or("more samples in chunks than in stsz")? as usize;
            samples.push(
                file.get(pos..pos + size)
                    .ok_or("sample outside the file")?
                    .to_vec(),
            );
            pos += size;
            next += 1;
        }
    }
    if next != sizes.len() {
        return Err(format!("chunks hold {next} samples, stsz {}", sizes.len()));
    }
    Ok(VideoTrack {
        tkhd_size,
        avc1_size,
        sample_count,
        sps,
        pps,
        nal_length_size,
        samples,
    })
}

/// A length-prefixed AVC sample as Annex B (start codes), with `prefix` NAL units (SPS, PPS)
/// in front.
pub fn to_annex_b(
    sample: &[u8],
    nal_length_size: usize,
    prefix: &[Vec<u8>],
) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    for nal in prefix {
        out.extend_from_slice(&[0, 0, 0, 1]);
        out.extend_from_slice(nal);
    }
    let mut at = 0;
    while at < sample.len() {
        let mut len = 0usize;
        for k in 0..nal_length_size {
            len = (len << 8) | usize::from(*sample.get(at + k).ok_or("truncated NAL length")?);
        }
        at += nal_length_size;
        let nal = sample.get(at..at + len).ok_or("NAL overruns the sample")?;
        out.extend_from_slice(&[0, 0, 0, 1]);
        out.extend_from_slice(nal);
        at += len;
    }
    Ok(out)
}
