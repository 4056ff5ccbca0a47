//! The peak resident memory of a child process, read where it is reaped (`wait4`'s
//! `ru_maxrss`). Used by tests/memory.rs and, included by path, by the benchmarks.

/// Waits for `command`, started here: whether it exited 0 (`Err` with its wait status
/// otherwise), and its peak resident memory in KiB.
pub fn run_with_peak_kib(command: &mut std::process::Command) -> (Result<(), i32>, i64) {
    // Reaped by the wait4 below, which also gives its peak memory.
    #[allow(clippy::zombie_processes)]
    let child = command.spawn().expect("the process starts");
    let (mut status, mut usage) = (0, unsafe { std::mem::zeroed::<libc::rusage>() });
    // SAFETY: wait4 on our own child, with valid pointers to locals.
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as i32, "waiting for the child");
    let exited = libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0;
    (if exited { Ok(()) } else { Err(status) }, usage.ru_maxrss)
}
