//! A team of threads for the parallel loops of one time step.
//!
//! A step of a large packing has several short parallel loops (the two integration halves,
//! packing, the pair kernel, the cross-chunk forces), each a fraction of a millisecond. A
//! pool whose idle workers go to sleep pays a wake-up (tens of microseconds, more on a
//! virtual machine) at every loop; the team's workers instead spin between loops for a
//! while ([`SPIN_FOR`]) and only then sleep, so a loop starts within a microsecond.
//!
//! Work is a numbered list of items (blocks of particles, chunks of pairs). Thread `t` of
//! `T` first takes the items of its own share, `t·items/T ..`, one at a time from its own
//! atomic counter, then helps the others with what is left of theirs (a busy core does not
//! hold the others up). Loops over the same particles thus mostly give each thread the same
//! slots. What an item computes depends only on the item, never on the thread that ran
//! it, so results are the same on any number of threads as long as the caller combines the
//! items' results in item order.
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// How long an idle worker spins before it sleeps.
pub const SPIN_FOR: Duration = Duration::from_millis(2);

/// The loop body the workers run: a type-erased `&(dyn Fn(usize) + Sync)` of the caller's
/// stack, valid while [`Team::for_each`] waits for the workers.
type Job = *const (dyn Fn(usize) + Sync);

struct Shared {
    /// incremented once per loop; a worker runs a loop when it sees a new value
    epoch: AtomicU64,
    /// per thread: next item of its share to claim
    next: Vec<Padded>,
    /// items of the current loop
    items: AtomicUsize,
    /// workers done with the current loop
    finished: AtomicUsize,
    stop: AtomicBool,
    /// an item panicked on a worker during the current loop
    panicked: AtomicBool,
    /// a loop is running (a loop started from inside one runs on its caller alone)
    busy: AtomicBool,
    job: Mutex<Option<SendJob>>,
    /// sleeping workers wait here
    sleep: Mutex<()>,
    wake: Condvar,
    sleepers: AtomicUsize,
}

/// A counter on a cache line of its own.
#[repr(align(128))]
struct Padded(AtomicUsize);

#[derive(Clone, Copy)]
struct SendJob(Job);
// SAFETY: the pointee is `Sync`, and `for_each` keeps it alive until every worker is done.
unsafe impl Send for SendJob {}

/// Threads that run numbered items in parallel (see the module documentation). A team of one
/// thread runs the items in order on the caller and starts no thread.
pub struct Team {
    requested: usize,
    threads: usize,
    shared: Arc<Shared>,
    workers: Vec<std::thread::JoinHandle<()>>,
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Team").field("threads", &self.threads).finish()
    }
}

impl Team {
    /// A team of `threads` threads (the caller and `threads − 1` workers; at least one).
    pub fn new(threads: usize) -> Team {
        let threads = threads.max(1);
        let shared = Arc::new(Shared {
            epoch: AtomicU64::new(0),
            next: (0..threads).map(|_| Padded(AtomicUsize::new(0))).collect(),
            items: AtomicUsize::new(0),
            finished: AtomicUsize::new(0),
            stop: AtomicBool::new(false),
            panicked: AtomicBool::new(false),
            busy: AtomicBool::new(false),
            job: Mutex::new(None),
            sleep: Mutex::new(()),
            wake: Condvar::new(),
            sleepers: AtomicUsize::new(0),
        });
        let mut workers = Vec::with_capacity(threads - 1);
        for k in 1..threads {
            let s = Arc::clone(&shared);
            let spawned = std::thread::Builder::new()
                .name(format!("grainwave-team-{k}"))
                .spawn(move || worker(&s, k, threads));
            match spawned {
                Ok(h) => workers.push(h),
                // no more threads: the team is smaller (results do not depend on its size)
                Err(_) => break,
            }
        }
        Team {
            requested: threads,
            threads: workers.len() + 1,
            shared,
            workers,
        }
    }

    /// A team of one thread: runs every loop on the caller.
    pub fn serial() -> Team {
        Team::new(1)
    }

    /// Number of threads, the caller included.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Runs `f(item)` for every item of `0..items`, each exactly once, on the team's threads;
    /// returns when all are done. On a team of one thread, or when called from inside another
    /// loop of the same team (or from two threads at once), in item order on the caller.
    pub fn for_each<F: Fn(usize) + Sync>(&self, items: usize, f: F) {
        let s = &*self.shared;
        if self.workers.is_empty() || items <= 1 || s.busy.swap(true, Ordering::Acquire) {
            (0..items).for_each(f);
            return;
        }
        let body: &(dyn Fn(usize) + Sync) = &f;
        // SAFETY (lifetime erasure): the workers use the job only between the epoch increment
        // below and their `finished` increment, and this function returns only after every
        // worker has incremented `finished`.
        let job: Job = unsafe { std::mem::transmute::<&(dyn Fn(usize) + Sync), Job>(body) };
        *s.job.lock().unwrap_or_else(|e| e.into_inner()) = Some(SendJob(job));
        s.items.store(items, Ordering::Relaxed);
        // shares of the requested size (should a worker have failed to start, the others
        // take its share)
        let t = self.requested;
        for (k, c) in s.next.iter().enumerate().take(t) {
            c.0.store(share(k, t, items).0, Ordering::Relaxed);
        }
        s.finished.store(0, Ordering::Relaxed);
        // SeqCst with the workers' `sleepers` increment: either they see this epoch or we
        // see them asleep and wake them
        s.epoch.fetch_add(1, Ordering::SeqCst);
        if s.sleepers.load(Ordering::SeqCst) > 0 {
            let _g = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            s.wake.notify_all();
        }
        let mine = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| claim(s, body, 0, t)));
        // the workers must be done with `body` before it goes out of scope, panic or not
        let workers = self.workers.len();
        while s.finished.load(Ordering::Acquire) < workers {
            std::hint::spin_loop();
        }
        *s.job.lock().unwrap_or_else(|e| e.into_inner()) = None;
        s.busy.store(false, Ordering::Release);
        if let Err(p) = mine {
            std::panic::resume_unwind(p);
        }
        if s.panicked.swap(false, Ordering::AcqRel) {
            panic!("an item of a team loop panicked on a worker thread");
        }
    }
}

/// Thread `k` of `t`'s share of `0..items`.
fn share(k: usize, t: usize, items: usize) -> (usize, usize) {
    (k * items / t, (k + 1) * items / t)
}

/// Thread `me` of `t`: claims and runs the items of its share, then of the others' shares,
/// until none is left.
fn claim(s: &Shared, f: &(dyn Fn(usize) + Sync), me: usize, t: usize) {
    let items = s.items.load(Ordering::Relaxed);
    for u in (0..t).map(|o| (me + o) % t) {
        let end = share(u, t, items).1;
        loop {
            let i = s.next[u].0.fetch_add(1, Ordering::Relaxed);
            if i >= end {
                break;
            }
            f(i);
        }
    }
}

fn worker(s: &Shared, me: usize, t: usize) {
    let mut seen = 0u64;
    loop {
        // wait for the next loop: spin, then sleep
        let idle = Instant::now();
        let mut spins = 0u32;
        loop {
            if s.stop.load(Ordering::Acquire) {
                return;
            }
            let e = s.epoch.load(Ordering::Acquire);
            if e != seen {
                seen = e;
                break;
            }
            spins = spins.wrapping_add(1);
            if !spins.is_multiple_of(1024) || idle.elapsed() < SPIN_FOR {
                std::hint::spin_loop();
                continue;
            }
            let g = s.sleep.lock().unwrap_or_else(|e| e.into_inner());
            s.sleepers.fetch_add(1, Ordering::SeqCst);
            let g = if s.epoch.load(Ordering::SeqCst) == seen && !s.stop.load(Ordering::SeqCst) {
                s.wake.wait(g).unwrap_or_else(|e| e.into_inner())
            } else {
                g
            };
            s.sleepers.fetch_sub(1, Ordering::SeqCst);
            drop(g);
        }
        let job = *s.job.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(SendJob(job)) = job {
            // SAFETY: see `Team::for_each`
            let f = unsafe { &*job };
            if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| claim(s, f, me, t))).is_err() {
                s.panicked.store(true, Ordering::Release);
            }
        }
        s.finished.fetch_add(1, Ordering::Release);
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        {
            let _g = self.shared.sleep.lock().unwrap_or_else(|e| e.into_inner());
            self.shared.wake.notify_all();
        }
        for h in self.workers.drain(..) {
            let _ = h.join();
        }
    }
}

thread_local! {
    static ONE_THREAD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with every system stepped on this thread using a team of one: for callers that
/// run several systems in parallel themselves (a sweep's variants), so that each does not
/// start a team of its own on the same cores.
pub fn one_thread<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            ONE_THREAD.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(ONE_THREAD.with(|c| c.replace(true)));
    f()
}

/// Threads a system stepped on this thread may use: the current rayon pool's, or one inside
/// [`one_thread`].
pub fn threads_here() -> usize {
    if ONE_THREAD.with(|c| c.get()) {
        1
    } else {
        rayon::current_num_threads()
    }
}

/// A slot in a `System` for its team: created on first use for the current rayon pool's
/// thread count, recreated when that changes; a clone starts without one.
#[derive(Default)]
pub struct TeamSlot(Option<Arc<Team>>);

impl TeamSlot {
    /// The team for `threads` threads.
    pub fn get(&mut self, threads: usize) -> Arc<Team> {
        let threads = threads.max(1);
        match &self.0 {
            Some(t) if t.requested == threads => Arc::clone(t),
            _ => {
                let t = Arc::new(Team::new(threads));
                self.0 = Some(Arc::clone(&t));
                t
            }
        }
    }
}

impl Clone for TeamSlot {
    fn clone(&self) -> Self {
        TeamSlot(None)
    }
}

impl std::fmt::Debug for TeamSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TeamSlot({:?})", self.0.as_ref().map(|t| t.threads()))
    }
}

/// A mutable slice shared by a team's loop whose items write disjoint parts of it.
#[derive(Debug, Clone, Copy)]
pub struct Disjoint<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: access goes through `Disjoint::range`, whose callers promise disjoint ranges.
unsafe impl<T: Send> Send for Disjoint<T> {}
unsafe impl<T: Send> Sync for Disjoint<T> {}

impl<T> Disjoint<T> {
    /// Shares `s` for the duration of its borrow.
    pub fn new(s: &mut [T]) -> Self {
        Disjoint {
            ptr: s.as_mut_ptr(),
            len: s.len(),
        }
    }

    /// Length of the shared slice.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the shared slice is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The shared slice's first element, for items that write scattered elements no other
    /// item touches (writing through it is `unsafe`, with the promise of [`Disjoint::range`]).
    pub fn as_mut_ptr(&self) -> *mut T {
        self.ptr
    }

    /// Elements `a..b`.
    ///
    /// # Safety
    /// No two live results may overlap, and the slice given to [`Disjoint::new`] must still
    /// be borrowed (not used otherwise) while they live.
    ///
    /// # Panics
    /// When `a..b` is not within the slice.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn range(&self, a: usize, b: usize) -> &mut [T] {
        assert!(a <= b && b <= self.len, "range {a}..{b} of {}", self.len);
        // SAFETY: in bounds (checked); disjointness is the caller's promise
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(a), b - a) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_runs_once_and_results_do_not_depend_on_the_team() {
        let n = 1000;
        let want: Vec<u64> = (0..n as u64).map(|i| i * i + 1).collect();
        for threads in [1, 2, 3] {
            let team = Team::new(threads);
            for round in 0..50 {
                let mut out = vec![0u64; n];
                let d = Disjoint::new(&mut out);
                team.for_each(n / 10, |k| {
                    // SAFETY: item k writes only its own ten elements
                    let s = unsafe { d.range(10 * k, 10 * k + 10) };
                    for (o, v) in s.iter_mut().enumerate() {
                        *v += ((10 * k + o) as u64).pow(2) + 1;
                    }
                });
                assert_eq!(out, want, "threads {threads} round {round}");
            }
        }
    }

    #[test]
    fn a_loop_inside_a_loop_runs_on_its_caller() {
        let team = Team::new(2);
        let count = AtomicUsize::new(0);
        team.for_each(4, |_| {
            team.for_each(5, |_| {
                count.fetch_add(1, Ordering::Relaxed);
            });
        });
        assert_eq!(count.load(Ordering::Relaxed), 20);
    }

    #[test]
    fn a_team_wakes_after_its_workers_slept() {
        let team = Team::new(2);
        let count = AtomicUsize::new(0);
        team.for_each(8, |_| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        std::thread::sleep(SPIN_FOR * 3);
        team.for_each(8, |_| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(count.load(Ordering::Relaxed), 16);
    }

    #[test]
    fn a_panicking_item_panics_the_caller_and_the_team_goes_on() {
        let team = Team::new(2);
        for _ in 0..20 {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                team.for_each(64, |k| assert!(k != 37, "item 37"));
            }));
            assert!(r.is_err());
        }
        let count = AtomicUsize::new(0);
        team.for_each(64, |_| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(count.load(Ordering::Relaxed), 64);
    }

    #[test]
    fn one_thread_holds_inside_its_scope_only() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
        pool.install(|| {
            assert_eq!(threads_here(), 3);
            assert_eq!(one_thread(threads_here), 1);
            let _ = std::panic::catch_unwind(|| one_thread(|| panic!("inside")));
            assert_eq!(threads_here(), 3);
        });
    }

    #[test]
    #[should_panic(expected = "range")]
    fn a_range_outside_the_slice_panics() {
        let mut v = vec![0; 4];
        let d = Disjoint::new(&mut v);
        // SAFETY: not reached past the bounds check
        let _ = unsafe { d.range(2, 5) };
    }
}
