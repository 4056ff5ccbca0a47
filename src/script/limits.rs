//! The sandbox's limits: each set explicitly, each changeable from the command line.

use std::time::Duration;

use crate::numbers::{Decimal, Whole};

/// Sandbox limits. Each is set explicitly (Rhai's own defaults differ between debug and
/// release builds) and each can be changed from the command line.
#[derive(Clone, Debug)]
pub struct ScriptLimits {
    pub max_operations: u64,
    /// Wall-clock time a script may run.
    pub timeout: Duration,
    pub max_call_levels: usize,
    pub max_expr_depth: usize,
    pub max_string_size: usize,
    pub max_array_size: usize,
    pub max_map_size: usize,
}

impl ScriptLimits {
    /// The ranges the command line accepts (0 would mean "no limit" to Rhai, so it is
    /// refused; the call depth stays well inside the script thread's stack).
    pub const OPERATIONS: Whole = Whole::new(1, 1_000_000_000_000);
    pub const TIMEOUT: Decimal = Decimal::above(0.0, 86_400.0);
    pub const CALL_DEPTH: Whole = Whole::new(1, 1000);
    pub const SIZE: Whole = Whole::new(1, 1_000_000_000);
}

impl Default for ScriptLimits {
    fn default() -> Self {
        Self {
            max_operations: 50_000_000,
            timeout: Duration::from_secs(10),
            max_call_levels: 64,
            max_expr_depth: 64,
            // Rhai checks sizes by walking the value, so a loop that grows an array costs
            // quadratic time; 65536 keeps such a runaway loop to a few seconds.
            max_string_size: 1 << 16,
            max_array_size: 1 << 16,
            max_map_size: 1 << 16,
        }
    }
}
