//! A recording that cannot be opened, or frames that cannot be placed on the timelines, give an
//! error that names the file, URL or frame.

mod common;

use uam_record::{RecordError, RecordOptions, RecordSink, Recorder};

fn create(sink: RecordSink) -> Result<Recorder, RecordError> {
    Recorder::create(
        sink,
        &common::robot(),
        &common::layout(),
        RecordOptions::default(),
    )
}

#[test]
fn a_file_in_a_missing_folder_names_the_path() {
    let path = std::env::temp_dir()
        .join("uam-record-no-such-folder-8c1f")
        .join("run.rrd");
    let err = create(RecordSink::File(path.clone()))
        .err()
        .expect("cannot create");
    match &err {
        RecordError::Create { path: p, source } => {
            assert_eq!(p, &path);
            assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
        }
        other => panic!("expected Create, got {other:?}"),
    }
    let message = err.to_string();
    assert!(message.contains(&path.display().to_string()), "{message}");
}

#[test]
fn a_url_that_is_not_a_proxy_url_is_refused_by_name() {
    let url = "http://localhost:9876/not-a-proxy".to_string();
    let err = create(RecordSink::Connect(Some(url.clone())))
        .err()
        .expect("not a proxy URL");
    match &err {
        RecordError::Connect { url: u, .. } => assert_eq!(u, &url),
        other => panic!("expected Connect, got {other:?}"),
    }
    assert!(err.to_string().contains(&url));
}

#[test]
fn frames_going_back_in_time_are_refused() {
    let path = common::temp_rrd("backwards.rrd");
    let mut rec = create(RecordSink::File(path.path().into())).expect("created");
    let frames = common::frames(3, 0.01);
    rec.log_frame(0, &frames[2]).expect("first frame");
    let err = rec
        .log_frame(1, &frames[0])
        .expect_err("time goes backwards");
    assert!(
        matches!(err, RecordError::InvalidFrame { step: 1, .. }),
        "{err:?}"
    );
    let mut nan = frames[1];
    nan.time = f64::NAN;
    let err = rec.log_frame(2, &nan).expect_err("non-finite time");
    assert!(
        matches!(err, RecordError::InvalidFrame { step: 2, .. }),
        "{err:?}"
    );
    rec.finish().expect("still finishes");
}

#[test]
fn a_diverged_frame_is_recorded_without_its_3d_state() {
    let path = common::temp_rrd("diverged.rrd");
    let mut rec = create(RecordSink::File(path.path().into())).expect("created");
    let mut frames = common::frames(5, 0.01);
    frames[4].q[0] = f64::NAN;
    for (i, f) in frames.iter().enumerate() {
        rec.log_frame(i as u64, f).expect("logged");
    }
    let stats = rec.finish().expect("finished");
    assert_eq!(stats.non_finite_frames, 1);
    assert_eq!(stats.transform_ticks, 4);
    assert_eq!(stats.scalar_rows, 5);
    common::read(path.path());
}

#[test]
fn no_viewer_at_the_url_is_reported_at_once_instead_of_blocking() {
    // A port that was free a moment ago: nothing listens there.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("free port")
        .port();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let err = create(RecordSink::Connect(Some(url.clone())))
        .err()
        .expect("no viewer");
    match &err {
        RecordError::Connect { url: u, detail } => {
            assert_eq!(u, &url);
            assert!(detail.contains("no Rerun viewer"), "{detail}");
        }
        other => panic!("expected Connect, got {other:?}"),
    }
}
