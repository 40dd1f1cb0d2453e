//! Starting an MPI job on this one machine, as the tests and the benchmark
//! do (a cluster job uses its scheduler's launcher instead: docs/mpi.md).

use std::process::Command;

/// `mpirun -n RANKS` (Open MPI), allowed to place more ranks than cores
/// (2-core CI runs 3 ranks) and to run as root (CI and containers run as
/// root, which Open MPI otherwise refuses). `$GAITLAB_MPIRUN` names
/// another mpirun. The program and its arguments are the caller's to add.
pub fn mpirun(ranks: usize) -> Command {
    let program = std::env::var_os("GAITLAB_MPIRUN").unwrap_or_else(|| "mpirun".into());
    let mut command = Command::new(program);
    command
        .args(["-n", &ranks.to_string(), "--oversubscribe"])
        // Open MPI's own switches for root, as variables: harmless when not root.
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
    command
}
