//! How `GraspBatch` (`vec_env.rs`) steps its copies on several threads: the calling thread
//! and `threads - 1` helpers of a rayon pool claim the next copies as they come free, so a
//! thread that wakes late or loses its core to another process does fewer and none waits on
//! a fixed share; a claim is a fraction of the copies left, large first (few hand-offs) and
//! single copies last (the threads end together).
//!
//! Each copy lives with its step's inputs and outputs in a [`Slot`] behind a mutex (locked
//! by the one thread that steps it), and the step's progress is shared through an `Arc`, so
//! a helper's job borrows nothing from the caller: the caller returns as soon as every copy
//! is stepped, without waiting for a helper that never started (on a loaded machine it may
//! not run for milliseconds) to find nothing left.
//!
//! Between steps the threads wait awake for [`STAY_AWAKE`] instead of sleeping: waking a
//! sleeping thread costs tens of microseconds on a virtual machine's idle core, which a
//! vector step would pay in its critical path twice (the helper at the start, the caller at
//! the end). A helper that found nothing to do in its step sleeps at once, so on a busy
//! machine, where helpers come late, no core is kept spinning.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use crate::grasp::{GraspCopy, OBSERVATION_LEN, Outcome, Task};

/// How long a thread waits awake where it would otherwise sleep: a helper for the next step
/// (spinning, and yielding its core to any other thread that wants it), the caller for the
/// helpers' last claims (spinning only). A vector step's serial part (Python, tens of microseconds) is
/// shorter; a caller that computes for longer between steps (a policy) costs a helper's core
/// this long per step at most.
pub(crate) const STAY_AWAKE: Duration = Duration::from_micros(200);

/// One copy with its inputs and outputs of a step.
pub(crate) struct Slot {
    pub(crate) copy: GraspCopy,
    /// In: the action (6 numbers in [-1, 1] after clipping, finite).
    pub(crate) action: [f64; 6],
    /// In: reset the copy with `seed` instead of stepping it.
    pub(crate) reset: bool,
    /// In: the seed of a reset (also of an autoreset).
    pub(crate) seed: u64,
    /// Out: what the step or reset gave.
    pub(crate) outcome: Outcome,
    /// Out: whether the copy was reset (asked to, or ended in an autoresetting step).
    pub(crate) was_reset: bool,
    /// Out: the observation the next step acts on.
    pub(crate) observation: [f32; OBSERVATION_LEN],
    /// Out: the last observation of an episode that ended in an autoresetting step.
    pub(crate) terminal: [f32; OBSERVATION_LEN],
    /// Out: whether `terminal` was written in this step.
    pub(crate) ended_here: bool,
    /// Out: why the step or reset failed.
    pub(crate) error: Option<String>,
}

impl Slot {
    /// A slot holding `copy`, with no step yet.
    pub(crate) fn new(copy: GraspCopy) -> Self {
        Self {
            copy,
            action: [0.0; 6],
            reset: false,
            seed: 0,
            outcome: Outcome::default(),
            was_reset: false,
            observation: [0.0; OBSERVATION_LEN],
            terminal: [0.0; OBSERVATION_LEN],
            ended_here: false,
            error: None,
        }
    }

    /// Steps (or, where `reset` says so, resets) the copy; with `autoreset`, a copy whose
    /// step ends its episode leaves its last observation in `terminal` and starts the next
    /// episode with `seed` at once.
    fn run(&mut self, task: &Task, autoreset: bool) -> Result<(), String> {
        self.ended_here = false;
        let copy = &mut self.copy;
        let mut was_reset = self.reset;
        if was_reset {
            copy.reset(self.seed).map_err(|e| format!("{e:#}"))?;
            self.outcome = Outcome {
                time: copy.time(),
                stop: -1,
                ..Outcome::default()
            };
        } else {
            let o = copy.step(task, &self.action);
            self.outcome = o;
            if autoreset && (o.terminated || o.truncated) {
                copy.write_observation(&mut self.terminal);
                self.ended_here = true;
                copy.reset(self.seed).map_err(|e| format!("{e:#}"))?;
                self.outcome.time = copy.time();
                was_reset = true;
            }
        }
        self.was_reset = was_reset;
        copy.write_observation(&mut self.observation);
        Ok(())
    }

    /// [`Slot::run`], a panic caught as an error (a helper's panic would end the process).
    fn run_caught(&mut self, task: &Task, autoreset: bool) {
        self.error = match catch_unwind(AssertUnwindSafe(|| self.run(task, autoreset))) {
            Ok(Ok(())) => None,
            Ok(Err(e)) => Some(e),
            Err(_) => Some("stepping the copy panicked".to_owned()),
        };
    }
}

/// A step's progress.
struct Progress {
    /// The first copy not yet claimed (the number of copies: none left).
    next: usize,
    /// Copies stepped.
    done: usize,
    task: Task,
    autoreset: bool,
}

/// The copies and the step in progress, shared by the caller and the helpers.
pub(crate) struct Shared {
    slots: Vec<Mutex<Slot>>,
    progress: Mutex<Progress>,
    /// Signalled when every copy of the step is done.
    finished: Condvar,
    /// `Progress::done`, read without the lock by the caller waiting awake.
    done: AtomicUsize,
    /// Steps begun: a helper waiting awake for the next step watches it.
    steps: AtomicU64,
    /// Threads a step runs on (the caller and the helpers).
    threads: usize,
}

/// A mutex's guard, poisoned or not (a panic while stepping is caught, so a poisoned lock
/// still holds a consistent value).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl Shared {
    /// `copies` to be stepped on `threads` threads.
    pub(crate) fn new(copies: Vec<GraspCopy>, threads: usize, task: Task) -> Arc<Self> {
        let n = copies.len();
        Arc::new(Self {
            slots: copies
                .into_iter()
                .map(|c| Mutex::new(Slot::new(c)))
                .collect(),
            progress: Mutex::new(Progress {
                next: n,
                done: n,
                task,
                autoreset: false,
            }),
            finished: Condvar::new(),
            done: AtomicUsize::new(n),
            steps: AtomicU64::new(0),
            threads,
        })
    }

    /// Copies.
    pub(crate) fn len(&self) -> usize {
        self.slots.len()
    }

    /// Copy `i`'s slot (`i` < [`Shared::len`]); between steps no other thread holds it.
    pub(crate) fn slot(&self, i: usize) -> MutexGuard<'_, Slot> {
        lock(&self.slots[i])
    }

    /// The next claim (a range of copies) with the step's settings, or `None` when every
    /// copy is claimed.
    fn claim(&self) -> Option<(std::ops::Range<usize>, Task, bool)> {
        let mut p = lock(&self.progress);
        let n = self.slots.len();
        if p.next >= n {
            return None;
        }
        let left = n - p.next;
        let k = if self.threads == 1 {
            left
        } else {
            left.div_ceil(2 * self.threads)
        };
        let range = p.next..p.next + k;
        p.next += k;
        Some((range, p.task, p.autoreset))
    }

    /// Runs claims until none is left; whether it ran any.
    fn work(&self) -> bool {
        let mut any = false;
        while let Some((range, task, autoreset)) = self.claim() {
            any = true;
            let k = range.len();
            for i in range {
                lock(&self.slots[i]).run_caught(&task, autoreset);
            }
            let mut p = lock(&self.progress);
            p.done += k;
            self.done.store(p.done, Ordering::Release);
            if p.done == self.slots.len() {
                self.finished.notify_all();
            }
        }
        any
    }

    /// A helper's job: claims while there are any, then, if it had some, waits awake for
    /// the next step ([`STAY_AWAKE`] at most) and claims again.
    fn help(&self) {
        loop {
            let seen = self.steps.load(Ordering::Acquire);
            if !self.work() {
                return;
            }
            let start = Instant::now();
            while self.steps.load(Ordering::Acquire) == seen {
                if start.elapsed() >= STAY_AWAKE {
                    return;
                }
                for _ in 0..64 {
                    std::hint::spin_loop();
                }
                std::thread::yield_now();
            }
        }
    }

    /// One step of every copy (the slots' inputs written), on the calling thread and, with a
    /// `pool`, its helpers; returns when every copy is stepped.
    pub(crate) fn step(
        self: &Arc<Self>,
        pool: Option<&rayon::ThreadPool>,
        awake: &Arc<AtomicBool>,
        task: Task,
        autoreset: bool,
    ) {
        {
            let mut p = lock(&self.progress);
            *p = Progress {
                next: 0,
                done: 0,
                task,
                autoreset,
            };
            self.done.store(0, Ordering::Release);
        }
        self.steps.fetch_add(1, Ordering::AcqRel);
        if let Some(pool) = pool {
            // A helper still awake from the last step takes this one; else one is started.
            if !awake.swap(true, Ordering::AcqRel) {
                for _ in 1..self.threads {
                    let (shared, awake) = (Arc::clone(self), Arc::clone(awake));
                    pool.spawn(move || {
                        shared.help();
                        awake.store(false, Ordering::Release);
                    });
                }
            }
        }
        self.work();
        let n = self.slots.len();
        let start = Instant::now();
        while self.done.load(Ordering::Acquire) < n && start.elapsed() < STAY_AWAKE {
            std::hint::spin_loop();
        }
        let mut p = lock(&self.progress);
        while p.done < n {
            p = self
                .finished
                .wait(p)
                .unwrap_or_else(PoisonError::into_inner);
        }
    }
}
