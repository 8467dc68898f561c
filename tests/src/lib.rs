//! System tests of the uam workspace live in `tests/tests/*.rs`, one file per behaviour.
