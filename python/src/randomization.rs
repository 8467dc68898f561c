//! Domain randomization of the grasp task (`randomize=` of `uam.gym.AerialGraspEnv` and
//! `uam.VecEnv`): the scene's `[randomize]` table with the argument's ranges over it, drawn at
//! every reset from a stream of the episode's seed (`uam_run::randomization`, the same draws as
//! `uam run` makes for that seed), so an episode is reproducible from its seed alone and each
//! copy of a batch draws its own without Python.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_run::randomization::Randomization as Ranges;
use uam_run::simulate::Prepared;

use crate::sim::Live;

/// The ranges of a batch, checked against its scene.
#[derive(Debug, Clone, Default)]
pub(crate) struct Randomization {
    ranges: Ranges,
}

impl Randomization {
    /// The scene's `[randomize]` table of `p` with `ranges` (`{key: (low, high)}`, if given)
    /// over it: every key known, every range two finite numbers with low <= high, both ends
    /// through the key's own check (the scene value's, against the robot too), and the scene
    /// able to take the key (a payload, a wind, dynamic actuators, the paper's sensors).
    /// Errors name the key.
    pub(crate) fn parse(ranges: Option<&Bound<'_, PyDict>>, p: &Prepared) -> PyResult<Self> {
        let scene = Ranges::of_scene(&p.scene).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let Some(ranges) = ranges else {
            return Ok(Self { ranges: scene });
        };
        let mut given: Vec<(String, Vec<f64>)> = Vec::new();
        for (k, v) in ranges.iter() {
            let name: String = k.extract().map_err(|_| {
                PyValueError::new_err(format!(
                    "randomize: key {}: expected a string",
                    k.repr().map_or_else(|_| "?".into(), |r| r.to_string())
                ))
            })?;
            let pair: Vec<f64> = v.extract().map_err(|_| {
                PyValueError::new_err(match uam_run::randomization::what(&name) {
                    Some(what) => format!(
                        "randomize[`{name}`]: expected a range (low, high) of two numbers ({what})"
                    ),
                    None => uam_run::randomization::RangeError::Unknown { key: name.clone() }
                        .to_string(),
                })
            })?;
            given.push((name, pair));
        }
        let given = Ranges::for_run(given, p).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self {
            ranges: scene.merged(&given),
        })
    }

    /// Whether no key is given.
    pub(crate) fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// The recorded draws: `(name, width)` of each given key, in the order of
    /// [`Self::draw`]'s values.
    pub(crate) fn names(&self) -> Vec<(&'static str, usize)> {
        self.ranges.names()
    }

    /// Numbers a reset records (the sum of the given keys' widths).
    pub(crate) fn len(&self) -> usize {
        self.ranges.len()
    }

    /// The values of the episode with `seed`, in the order of [`Self::names`].
    pub(crate) fn draw(&self, seed: u64) -> Vec<f64> {
        self.ranges.draw(seed)
    }

    /// The episode of `p` (already with its seed) with `values` ([`Self::draw`]) applied.
    pub(crate) fn start(&self, p: Prepared, values: &[f64]) -> anyhow::Result<(Prepared, Live)> {
        let r = self.ranges.apply(p, values);
        let (episode, controller) = r.build()?;
        let live = Live::started(episode, controller)?;
        Ok((r.prepared, live))
    }
}
