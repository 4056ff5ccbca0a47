//! Settings of the footlight process itself, made once at start by the binary.

/// Keeps memory that the driver frees between frames instead of handing it back to the
/// system and faulting it in again on the next frame.
///
/// Mesa's lavapipe allocates and frees several megabytes on its queue thread for every
/// frame. glibc returns the freed top of a thread's heap to the kernel (`madvise`
/// `MADV_DONTNEED`) as soon as it exceeds the trim threshold, and serves large requests
/// with fresh `mmap`s, so each frame touches those pages anew: on the bench scene ~7,000
/// page faults a frame and a quarter of the CPU time in the kernel (docs/performance.md,
/// "Page faults"). A fixed trim threshold of 512 MiB and the largest mmap threshold keep
/// that memory in the process; peak memory does not grow, since the same pages are
/// reused frame after frame. Left alone when `GLIBC_TUNABLES` is set (the user chose) and
/// on systems without glibc.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        if std::env::var_os("GLIBC_TUNABLES").is_some() {
            return;
        }
        // SAFETY: mallopt only changes allocator parameters; it is called before any other
        // thread exists.
        unsafe {
            libc::mallopt(libc::M_TRIM_THRESHOLD, 512 << 20);
            // The largest glibc accepts on 64-bit systems (4 MiB * sizeof(long)).
            libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        }
    }
}

/// A private `XDG_RUNTIME_DIR` for the drivers when the environment has none.
///
/// On a headless machine Mesa looks for a Wayland display and prints `XDG_RUNTIME_DIR is
/// invalid or not set` (twice a run) when that variable is unset or names no folder. The
/// folder is only where a display server's sockets would be; footlight opens no display. So
/// when it is missing, footlight points it at a new empty folder of its own (mode 0700,
/// removed when the returned guard drops) before any driver is loaded, and the message is
/// not printed. A variable that names a folder is left as it is. It is set before any other
/// thread starts: child processes footlight starts (none, in normal use) would see it too.
pub fn private_runtime_dir() -> Option<tempfile::TempDir> {
    let set = std::env::var_os("XDG_RUNTIME_DIR").filter(|d| std::path::Path::new(d).is_dir());
    if set.is_some() {
        return None;
    }
    let dir = tempfile::Builder::new().prefix("footlight-runtime-").tempdir().ok()?;
    // SAFETY (edition 2024 would ask): called first thing in main, with one thread.
    std::env::set_var("XDG_RUNTIME_DIR", dir.path());
    Some(dir)
}

/// Reports a panic (always a bug in footlight) as one line: that it is an internal error,
/// where it happened, and how to report it. The backtrace follows only when
/// `RUST_BACKTRACE` asks for it. Only the first panic of the process is reported: a panic
/// on a worker thread often makes the thread that waits for it panic too. The exit status
/// stays 101, Rust's status for a panic.
pub fn report_panics_as_bugs() {
    static REPORTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    std::panic::set_hook(Box::new(|info| {
        if REPORTED.swap(true, std::sync::atomic::Ordering::SeqCst) {
            return;
        }
        let message = crate::error::panic_text(info.payload());
        let place = info.location().map(|l| format!(" at {}:{}", l.file(), l.line()));
        let backtrace = std::backtrace::Backtrace::capture();
        let hint = match backtrace.status() {
            std::backtrace::BacktraceStatus::Captured => String::new(),
            _ => " (RUST_BACKTRACE=1 adds the backtrace)".into(),
        };
        eprintln!(
            "footlight: internal error{}: {message}. This is a bug in footlight {}; please \
             report it with the command line and the script that caused it{hint}.",
            place.unwrap_or_default(),
            env!("CARGO_PKG_VERSION"),
        );
        if backtrace.status() == std::backtrace::BacktraceStatus::Captured {
            eprintln!("{backtrace}");
        }
    }));
}
