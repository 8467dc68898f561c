//! How big a command's plan may be, checked before any work starts: the runs of a sweep or a
//! study, the scene variants of `--vary`, the physics steps of a whole plan, a tuning's swarm
//! and budget, a study's bootstrap, and the threads of `--jobs`. Each limit is far above what a
//! night on a workstation (or a cluster's shards) computes, and far below what exhausts memory
//! or time before the first result: a plan over a limit is refused at once (in microseconds,
//! from the counts alone, never by building it), naming the option, its size and the limit.
//! One run's own size is checked by [`crate::simulate::RunSize::check`]
//! ([`crate::simulate::MAX_PHYSICS_STEPS`]).
//!
//! The limits are documented in `docs/studies.md`; change them there too.

/// Runs in one sweep or study plan (seeds x controllers x scene variants), shards included: a
/// plan of this size holds about 100 MB of run ids, and at the paper scene's speed it is about
/// two core-years of work.
pub const MAX_RUNS: u64 = 1_000_000;

/// Values of one `--vary` key.
pub const MAX_VARY_VALUES: u64 = 1_000;

/// Scene variants of a sweep (the product of the `--vary` keys' value counts): each is written,
/// parsed and checked by one control period before the first run.
pub const MAX_VARIANTS: u64 = 1_000;

/// Physics steps summed over a plan's runs (at about 10 us a step: about 100 core-days).
pub const MAX_PLAN_PHYSICS_STEPS: f64 = 1e12;

/// Particles of a tuning's swarm.
pub const MAX_PARTICLES: u64 = 10_000;

/// Evaluations of a tuning (`--budget`).
pub const MAX_BUDGET: u64 = 1_000_000;

/// Bootstrap resamples per interval (`--resamples`): 8 bytes each are held per interval.
pub const MAX_RESAMPLES: u64 = 1_000_000;

/// Segments of one tool path (`[[path.segment]]`): each is built and checked before the run,
/// and a sample looks its segment up; a path of this many is far longer than any real task.
/// (The path's reachability check itself is bounded by the run's duration:
/// [`crate::scene::Scene::path_horizon`].)
pub const MAX_PATH_SEGMENTS: usize = 10_000;

/// Memory that the copies of one batch of environments (Python's `uam.VecEnv`,
/// `uam.sb3.VecEnv`) may take, estimated from one copy before any is made: 16 GiB, thousands
/// of copies of any scene (far more than a machine's cores step at a useful rate), and a
/// clear error instead of an allocation failure that ends the interpreter.
pub const MAX_BATCH_BYTES: u64 = 16 << 30;

/// Threads per core that `--jobs` may start: each run is single-threaded, so more threads than
/// cores only share them.
pub const MAX_JOBS_PER_CORE: usize = 4;

/// A plan over a limit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{option}: {what} would be {value}, more than the limit of {limit}; {hint}")]
pub struct TooLarge {
    /// The option (or options) that set the size, as the user typed them.
    pub option: String,
    /// What is counted ("the plan's runs").
    pub what: &'static str,
    /// The size asked for, as text (it may not fit an integer).
    pub value: String,
    /// The limit, as text.
    pub limit: String,
    /// What to do instead.
    pub hint: &'static str,
}

fn over(
    option: &str,
    what: &'static str,
    value: String,
    limit: String,
    hint: &'static str,
) -> TooLarge {
    TooLarge {
        option: option.to_string(),
        what,
        value,
        limit,
        hint,
    }
}

/// Refuses a count above `limit` (`value` as given: counts that overflow come saturated).
fn count(
    option: &str,
    what: &'static str,
    value: u128,
    limit: u64,
    hint: &'static str,
) -> Result<u64, TooLarge> {
    if value > u128::from(limit) {
        return Err(over(
            option,
            what,
            value.to_string(),
            limit.to_string(),
            hint,
        ));
    }
    Ok(value as u64)
}

/// The runs of a plan of `seeds` x `controllers` x `variants`, refused above [`MAX_RUNS`];
/// `option` names what set the size.
pub fn plan_runs(
    option: &str,
    seeds: u64,
    controllers: usize,
    variants: u64,
) -> Result<u64, TooLarge> {
    let runs = u128::from(seeds)
        .saturating_mul(controllers as u128)
        .saturating_mul(u128::from(variants));
    count(
        option,
        "the plan's runs",
        runs,
        MAX_RUNS,
        "split the seeds over several sweeps, or fewer values",
    )
}

/// The values of one `--vary` key (`option` is the argument), refused above
/// [`MAX_VARY_VALUES`].
pub fn vary_values(option: &str, values: u128) -> Result<u64, TooLarge> {
    count(
        option,
        "the key's values",
        values,
        MAX_VARY_VALUES,
        "use a coarser grid",
    )
}

/// The scene variants of `--vary` keys with these value counts, refused above
/// [`MAX_VARIANTS`].
pub fn variants(value_counts: impl IntoIterator<Item = usize>) -> Result<u64, TooLarge> {
    let product = value_counts
        .into_iter()
        .fold(1u128, |p, n| p.saturating_mul(n as u128));
    count(
        "--vary",
        "the scene variants (every combination of the varied values)",
        product,
        MAX_VARIANTS,
        "vary fewer keys at once, or use coarser grids",
    )
}

/// Refuses a plan of `runs` runs taking `total_steps` physics steps in all above
/// [`MAX_PLAN_PHYSICS_STEPS`].
pub fn plan_steps(option: &str, runs: u64, total_steps: f64) -> Result<(), TooLarge> {
    if total_steps.is_nan() || total_steps > MAX_PLAN_PHYSICS_STEPS {
        return Err(over(
            option,
            "the plan's physics steps",
            format!("{total_steps:.3e} over {runs} runs"),
            format!("{MAX_PLAN_PHYSICS_STEPS:.0e}"),
            "fewer runs, a shorter --duration, or shards on several machines",
        ));
    }
    Ok(())
}

/// A tuning's swarm and budget: at least 2 particles, at most [`MAX_PARTICLES`]; a budget of
/// at least two generations, at most [`MAX_BUDGET`]. Also refuses `budget x runs` runs above
/// [`MAX_RUNS`], where `runs` are the training runs of all restarts (restarts x seeds x
/// conditions). Returns a usage message for the first violation.
pub fn tuning(particles: u64, budget: u64, runs: u64) -> Result<(), String> {
    count(
        "--particles",
        "the swarm",
        u128::from(particles),
        MAX_PARTICLES,
        "a few dozen particles are usual",
    )
    .map_err(|e| e.to_string())?;
    count(
        "--budget",
        "the evaluations",
        u128::from(budget),
        MAX_BUDGET,
        "a few hundred evaluations are usual",
    )
    .map_err(|e| e.to_string())?;
    if particles < 2 || u128::from(budget) < 2 * u128::from(particles) {
        return Err(format!(
            "--budget {budget} must be at least twice --particles {particles} (and --particles at least 2)"
        ));
    }
    count(
        "--budget x --restarts x --seeds x --vary",
        "the training runs",
        u128::from(budget).saturating_mul(u128::from(runs)),
        MAX_RUNS,
        "fewer training seeds or a smaller budget",
    )
    .map_err(|e| e.to_string())?;
    Ok(())
}

/// The copies of a batch of environments (`option`: the argument that set them), each
/// estimated at `bytes_per_copy` bytes, refused when they would take more than
/// [`MAX_BATCH_BYTES`] in all.
pub fn batch_copies(option: &str, copies: u64, bytes_per_copy: u64) -> Result<u64, TooLarge> {
    let per_copy = bytes_per_copy.max(1);
    let most = MAX_BATCH_BYTES / per_copy;
    if copies > most {
        let total = u128::from(copies) * u128::from(per_copy);
        return Err(over(
            option,
            "the copies' memory",
            format!(
                "{:.3} GiB ({copies} copies of about {per_copy} bytes)",
                total as f64 / f64::from(1u32 << 30)
            ),
            format!("{} GiB ({most} copies)", MAX_BATCH_BYTES >> 30),
            "fewer copies (a few per core step fastest), or several processes",
        ));
    }
    Ok(copies)
}

/// Bootstrap resamples: at least 1, at most [`MAX_RESAMPLES`]. Returns a usage message.
pub fn resamples(n: u64) -> Result<(), String> {
    if n == 0 {
        return Err("--resamples: must be at least 1".into());
    }
    count(
        "--resamples",
        "the bootstrap resamples per interval",
        u128::from(n),
        MAX_RESAMPLES,
        "10000 give intervals to about 1 % of their width",
    )
    .map(|_| ())
    .map_err(|e| e.to_string())
}

/// The threads to start for `requested` jobs (0: one per core) and `runs` runs on `cores`
/// cores: never more than the runs, nor more than [`MAX_JOBS_PER_CORE`] per core. The second
/// value says why a request was capped (for a warning line), `None` when it was obeyed.
pub fn jobs(requested: usize, runs: usize, cores: usize) -> (usize, Option<String>) {
    let cores = cores.max(1);
    let asked = if requested == 0 { cores } else { requested };
    let most = (MAX_JOBS_PER_CORE * cores).min(runs.max(1));
    if asked <= most {
        return (asked, None);
    }
    let why = if most == runs.max(1) && runs.max(1) < MAX_JOBS_PER_CORE * cores {
        format!("--jobs {asked} capped to {most}: there are {runs} runs to do")
    } else {
        format!(
            "--jobs {asked} capped to {most}: {MAX_JOBS_PER_CORE} threads per core on {cores} cores (each run is single-threaded)"
        )
    };
    (most, (requested != 0).then_some(why))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plans_that_overflow_are_refused_not_wrapped() {
        assert!(plan_runs("--seeds", u64::MAX, 2, u64::MAX).is_err());
        assert_eq!(plan_runs("--seeds", 100, 2, 3), Ok(600));
        assert!(plan_runs("--seeds", MAX_RUNS / 2 + 1, 2, 1).is_err());
        assert!(variants([1000, 2]).is_err());
        assert_eq!(variants([10, 10]), Ok(100));
        assert_eq!(variants([]), Ok(1));
    }

    #[test]
    fn a_swarm_of_two_to_the_63_is_refused_without_overflow() {
        let e = tuning(9_223_372_036_854_775_808, 160, 3).unwrap_err();
        assert!(e.contains("--particles"), "{e}");
        assert!(tuning(16, 20, 3).unwrap_err().contains("twice"));
        assert!(tuning(16, 160, 3).is_ok());
        assert!(tuning(16, 160, u64::MAX).unwrap_err().contains("--seeds"));
    }

    #[test]
    fn batches_are_refused_from_their_counts_before_any_copy_is_made() {
        assert_eq!(batch_copies("num_envs", 64, 1 << 20), Ok(64));
        let most = MAX_BATCH_BYTES / (1 << 20);
        assert_eq!(batch_copies("num_envs", most, 1 << 20), Ok(most));
        let e = batch_copies("num_envs", most + 1, 1 << 20).unwrap_err();
        assert_eq!(e.option, "num_envs");
        assert!(e.to_string().contains("16 GiB"), "{e}");
        // 2^64 - 1 copies: refused without overflowing the product.
        assert!(batch_copies("num_envs", u64::MAX, u64::MAX).is_err());
        assert!(batch_copies("num_envs", u64::MAX, 0).is_err());
    }

    #[test]
    fn jobs_are_capped_by_runs_and_cores() {
        assert_eq!(jobs(0, 10, 2), (2, None));
        assert_eq!(jobs(3, 10, 2), (3, None));
        let (n, why) = jobs(100_000, 1000, 2);
        assert_eq!(n, 8);
        assert!(why.unwrap().contains("per core"));
        let (n, why) = jobs(6, 3, 2);
        assert_eq!(n, 3);
        assert!(why.unwrap().contains("3 runs"));
        // The default never warns, even with fewer runs than cores.
        assert_eq!(jobs(0, 1, 16), (1, None));
    }

    #[test]
    fn resamples_between_one_and_the_limit() {
        assert!(resamples(0).is_err());
        assert!(resamples(1).is_ok());
        assert!(resamples(MAX_RESAMPLES).is_ok());
        assert!(resamples(1_000_000_000_000).is_err());
    }

    #[test]
    fn steps_of_a_plan() {
        assert!(plan_steps("--seeds", 200, 200.0 * 7e4).is_ok());
        assert!(plan_steps("--seeds", 1_000_000, 1e15).is_err());
        assert!(plan_steps("--seeds", 1, f64::NAN).is_err());
    }
}
