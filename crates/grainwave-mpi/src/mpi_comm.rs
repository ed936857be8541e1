//! [`Comm`] over MPI (rsmpi).
use grainwave_dem::domain::Comm;
use mpi::collective::SystemOperation;
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use std::cell::Cell;
use std::time::Instant;

/// The ranks of `MPI_COMM_WORLD`. Initialises MPI on creation and finalises it on drop.
pub struct MpiComm {
    world: SimpleCommunicator,
    waited: Cell<f64>,
    // dropped last: MPI_Finalize
    _universe: mpi::environment::Universe,
}

impl MpiComm {
    /// Initialises MPI (once per process); `None` when it was initialised already.
    pub fn init() -> Option<Self> {
        let universe = mpi::initialize()?;
        let world = universe.world();
        Some(MpiComm {
            world,
            waited: Cell::new(0.0),
            _universe: universe,
        })
    }

    /// Stops every rank (`MPI_Abort`), after a rank's error has been printed.
    pub fn abort(&self, code: i32) -> ! {
        self.world.abort(code)
    }

    fn timed<T>(&self, f: impl FnOnce() -> T) -> T {
        let t = Instant::now();
        let r = f();
        self.waited.set(self.waited.get() + t.elapsed().as_secs_f64());
        r
    }
}

impl Comm for MpiComm {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn sum(&self, v: &mut [f64]) {
        let mut out = vec![0.0; v.len()];
        self.timed(|| {
            self.world
                .all_reduce_into(&v[..], &mut out[..], SystemOperation::sum())
        });
        v.copy_from_slice(&out);
    }

    fn max(&self, v: &mut [f64]) {
        let mut out = vec![0.0; v.len()];
        self.timed(|| {
            self.world
                .all_reduce_into(&v[..], &mut out[..], SystemOperation::max())
        });
        v.copy_from_slice(&out);
    }

    fn exchange(&self, send: Vec<Vec<u64>>) -> Vec<Vec<u64>> {
        let size = self.size();
        assert_eq!(send.len(), size, "one buffer per rank");
        let counts: Vec<i32> = send
            .iter()
            .map(|b| i32::try_from(b.len()).expect("a message of fewer than 2^31 words"))
            .collect();
        let mut rcounts = vec![0i32; size];
        self.timed(|| self.world.all_to_all_into(&counts[..], &mut rcounts[..]));
        let displs = offsets(&counts);
        let rdispls = offsets(&rcounts);
        let flat: Vec<u64> = send.concat();
        let total: usize = rcounts.iter().map(|&c| c as usize).sum();
        let mut recv = vec![0u64; total];
        {
            let sp = Partition::new(&flat[..], &counts[..], &displs[..]);
            let mut rp = PartitionMut::new(&mut recv[..], &rcounts[..], &rdispls[..]);
            self.timed(|| self.world.all_to_all_varcount_into(&sp, &mut rp));
        }
        rdispls
            .iter()
            .zip(&rcounts)
            .map(|(&d, &c)| recv[d as usize..(d + c) as usize].to_vec())
            .collect()
    }

    fn waited_s(&self) -> f64 {
        self.waited.get()
    }
}

fn offsets(counts: &[i32]) -> Vec<i32> {
    let mut acc = 0;
    counts
        .iter()
        .map(|&c| {
            let d = acc;
            acc += c;
            d
        })
        .collect()
}
