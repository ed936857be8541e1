//! Started by `mpirun -np N` (N > 1): every command but `bench packing` in a build with the
//! `mpi` feature runs one process on the threads of one machine, so N copies would each run
//! the whole command and write the same files. Refused, with what to do instead
//! (docs/scaling.md).

/// The launchers' variables that give the number of ranks: Open MPI, MPICH/Intel MPI (PMI),
/// MPICH's Hydra.
const RANK_COUNT_VARS: [&str; 3] = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"];

/// The number of ranks this process was started with by an MPI launcher, if more than one.
pub fn launched_ranks(get: impl Fn(&str) -> Option<String>) -> Option<(usize, &'static str)> {
    RANK_COUNT_VARS
        .iter()
        .find_map(|v| {
            get(v)
                .and_then(|s| s.trim().parse::<usize>().ok())
                .map(|n| (n, *v))
        })
        .filter(|(n, _)| *n > 1)
}

/// Refuses to run as one of several MPI ranks.
pub fn refuse_several_ranks() -> miette::Result<()> {
    if let Some((n, var)) = launched_ranks(|v| std::env::var(v).ok()) {
        miette::bail!(
            help = "run one process: `grainwave run SCENARIO --threads N` uses the cores of one machine; for many \
                    scenarios on a cluster, `grainwave sweep ... --slurm` runs each variant as an array task (docs/cluster.md); \
                    on MPI ranks today: `grainwave bench packing` in a build with `cargo build --release --features mpi` \
                    (docs/scaling.md)",
            "grainwave was started as one of {n} MPI ranks ({var}={n}), but this command runs as one process \
             (and this build {}): each rank would run the whole command and write the same files",
            if cfg!(feature = "mpi") {
                "has MPI for `bench packing` only"
            } else {
                "has no MPI"
            }
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn ranks_are_read_from_the_launchers_variables() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| pairs.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
        };
        assert_eq!(super::launched_ranks(env(&[])), None);
        assert_eq!(super::launched_ranks(env(&[("OMPI_COMM_WORLD_SIZE", "1")])), None);
        assert_eq!(
            super::launched_ranks(env(&[("OMPI_COMM_WORLD_SIZE", "4")])),
            Some((4, "OMPI_COMM_WORLD_SIZE"))
        );
        assert_eq!(
            super::launched_ranks(env(&[("PMI_SIZE", "2")])),
            Some((2, "PMI_SIZE"))
        );
        assert_eq!(super::launched_ranks(env(&[("PMI_SIZE", "x")])), None);
    }
}
