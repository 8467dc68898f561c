//! `uam._uam`: the native half of the `uam` Python package. The model (`Robot`), scenes
//! (`Scene`), whole runs (`run`; any robot's, `run_any`), a step API (`Sim`; any robot's, `AnySim`), sweeps (`sweep`), paired studies (`study`), tuning (`tune`) and the Gymnasium task
//! in batches (`GraspBatch`), over the workspace's crates; the pure-Python half (`uam/`) adds
//! results, the Gymnasium environments and stubs.

mod any_run;
mod any_sim;
mod convert;
mod errors;
mod grasp;
mod multibody;
mod randomization;
mod robot;
mod run;
mod scene;
mod signals;
mod sim;
mod study;
mod sweep;
mod thread_bound;
mod types;
mod vec_env;
mod vec_step;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _uam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("COORDINATES", uam_model::record::COORDINATES.to_vec())?;
    m.add(
        "COORDINATE_UNITS",
        uam_model::record::COORDINATE_UNITS.to_vec(),
    )?;
    m.add("TASK", uam_model::record::TASK.to_vec())?;
    m.add("INPUTS", uam_model::record::INPUTS.to_vec())?;
    m.add("MEASURED", uam_model::interface::MEASURED.to_vec())?;
    m.add("TIMESERIES_COLUMNS", uam_run::timeseries::columns())?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<multibody::Multibody>()?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<types::Measurement>()?;
    m.add_class::<types::Reference>()?;
    m.add_class::<types::Observation>()?;
    m.add_class::<types::Truth>()?;
    m.add_class::<types::Onboard>()?;
    m.add_class::<sim::Sim>()?;
    m.add_class::<any_sim::AnySim>()?;
    m.add_class::<vec_env::GraspBatch>()?;
    m.add_function(wrap_pyfunction!(convert::integer_arg, m)?)?;
    m.add_function(wrap_pyfunction!(convert::texts_arg, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(any_run::run_any, m)?)?;
    m.add_function(wrap_pyfunction!(run::compare_table, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(study::study, m)?)?;
    m.add_function(wrap_pyfunction!(study::tune, m)?)?;
    Ok(())
}
