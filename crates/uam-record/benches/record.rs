//! Time to record a 70 s run logged at 1 kHz (70,000 frames) with the default rates, into a
//! temporary `.rrd` file. The file size is printed once before the measurement.

use criterion::{Criterion, criterion_group, criterion_main};
use uam_record::{RecordOptions, RecordSink, record_run};

#[path = "../tests/common/mod.rs"]
mod common;

fn record_70s(c: &mut Criterion) {
    let robot = common::robot();
    let layout = common::layout();
    let frames = common::frames(70_000, 1e-3);
    let events = common::events();
    let path = common::temp_rrd("bench_70s.rrd");
    let record = || {
        record_run(
            RecordSink::File(path.path().into()),
            &robot,
            &layout,
            &frames,
            &events,
            RecordOptions::default(),
        )
        .expect("recording succeeds")
    };
    let stats = record();
    eprintln!(
        "70 s at 1 kHz: {} bytes, {} transform ticks, {} scalar rows, {} path updates",
        stats.file_bytes.unwrap_or(0),
        stats.transform_ticks,
        stats.scalar_rows,
        stats.path_updates
    );
    let mut group = c.benchmark_group("record");
    group.sample_size(10);
    group.bench_function("record_run_70s_1khz_default_rates", |b| b.iter(record));
    group.finish();
}

criterion_group!(benches, record_70s);
criterion_main!(benches);
