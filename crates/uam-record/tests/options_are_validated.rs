//! Rates and scales must be positive and finite; the error names the field.

mod common;

use uam_record::{RecordError, RecordOptions, RecordSink, Recorder};

fn field_of(options: RecordOptions) -> &'static str {
    match options.validate() {
        Err(RecordError::InvalidOptions { field, .. }) => field,
        other => panic!("expected InvalidOptions, got {other:?}"),
    }
}

#[test]
fn defaults_are_valid() {
    let o = RecordOptions::default();
    o.validate().expect("defaults are valid");
    assert_eq!(o.transform_rate_hz, 100.0);
    assert_eq!(o.scalar_rate_hz, 1000.0);
}

#[test]
fn zero_negative_and_non_finite_rates_are_rejected_by_name() {
    let d = RecordOptions::default;
    let cases = [
        (
            RecordOptions {
                transform_rate_hz: 0.0,
                ..d()
            },
            "transform_rate_hz",
        ),
        (
            RecordOptions {
                transform_rate_hz: -5.0,
                ..d()
            },
            "transform_rate_hz",
        ),
        (
            RecordOptions {
                scalar_rate_hz: 0.0,
                ..d()
            },
            "scalar_rate_hz",
        ),
        (
            RecordOptions {
                scalar_rate_hz: -1.0,
                ..d()
            },
            "scalar_rate_hz",
        ),
        (
            RecordOptions {
                scalar_rate_hz: f64::NAN,
                ..d()
            },
            "scalar_rate_hz",
        ),
        (
            RecordOptions {
                path_rate_hz: f64::INFINITY,
                ..d()
            },
            "path_rate_hz",
        ),
        (
            RecordOptions {
                thrust_scale_m_per_n: 0.0,
                ..d()
            },
            "thrust_scale_m_per_n",
        ),
        (
            RecordOptions {
                wind_scale_m_per_n: -0.1,
                ..d()
            },
            "wind_scale_m_per_n",
        ),
    ];
    for (options, field) in cases {
        assert_eq!(field_of(options), field);
    }
    let message = RecordOptions {
        scalar_rate_hz: -1.0,
        ..d()
    }
    .validate()
    .expect_err("invalid")
    .to_string();
    assert!(
        message.contains("scalar_rate_hz") && message.contains("-1"),
        "{message}"
    );
}

#[test]
fn the_recorder_refuses_invalid_options_before_creating_the_file() {
    let path = common::temp_rrd("never_created.rrd");
    let options = RecordOptions {
        transform_rate_hz: 0.0,
        ..RecordOptions::default()
    };
    let err = Recorder::create(
        RecordSink::File(path.path().into()),
        &common::robot(),
        &common::layout(),
        options,
    )
    .err()
    .expect("invalid options are refused");
    assert!(matches!(
        err,
        RecordError::InvalidOptions {
            field: "transform_rate_hz",
            ..
        }
    ));
    assert!(!path.path().exists());
}
