//! The memory this process may really use, and the one check made before every allocation that
//! grows with an input.
//!
//! The budget is the smallest of three limits, each read when asked (so a test or a caller that
//! lowers a limit sees it at once):
//!
//! * the **address-space limit** (`RLIMIT_AS`, `ulimit -v`) less the address space the process
//!   already maps — thread stacks count here, resident or not;
//! * the **cgroup limit** (v2 `memory.max` less `memory.current`, or v1
//!   `memory.limit_in_bytes` less `memory.usage_in_bytes`) of the process's own cgroup;
//! * the machine's **available memory** (`MemAvailable` of `/proc/meminfo`).
//!
//! A limit that cannot be read (another operating system, no cgroup) does not constrain. Every
//! size that grows with an argument — thread stacks, image buffers, tables of chunk results, VEGAS
//! increments, discrepancy inputs, input files — goes through [`check`] before it is allocated,
//! so a run that cannot fit stops with the number of bytes it needed instead of being killed
//! half-way.
//!
//! # Example
//! ```
//! // A small table fits; an absurd one is refused with what it needed.
//! mcint::memory::check("a table", 1 << 20).unwrap();
//! let e = mcint::memory::check("a table", u64::MAX).unwrap_err();
//! assert_eq!(e.needed, u64::MAX);
//! ```

use std::fmt;

/// Which limit bounds the memory budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Limit {
    /// The address-space limit, `RLIMIT_AS`.
    AddressSpace,
    /// The cgroup's memory limit.
    Cgroup,
    /// The machine's available memory.
    Available,
    /// No limit could be read: the budget is the largest size this process can address.
    None,
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(match self {
            Limit::AddressSpace => "the address-space limit (ulimit -v)",
            Limit::Cgroup => "the cgroup's memory limit",
            Limit::Available => "the machine's available memory",
            Limit::None => "the address space",
        })
    }
}

/// The bytes this process may still allocate, and the limit that sets them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Bytes left under the tightest limit.
    pub bytes: u64,
    /// That limit.
    pub limit: Limit,
}

/// A size that does not fit the memory budget.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} needs {} but {} is left under {}",
    bytes(*needed),
    bytes(budget.bytes),
    budget.limit
)]
pub struct MemoryError {
    /// What would have been allocated.
    pub what: &'static str,
    /// The bytes it needs (saturated at `u64::MAX`).
    pub needed: u64,
    /// The budget it was checked against.
    pub budget: Budget,
}

/// A byte count for people: `512 B`, `3.2 MiB`, `1.5e9 GiB`.
pub fn bytes(n: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if n < 1024 {
        return format!("{n} B");
    }
    let mut v = n as f64 / 1024.0;
    for unit in &UNITS[..UNITS.len() - 1] {
        if v < 1024.0 {
            return format!("{v:.1} {unit}");
        }
        v /= 1024.0;
    }
    if v < 1e4 {
        format!("{v:.1} TiB")
    } else {
        format!("{v:.2e} TiB")
    }
}

/// The memory this process may still allocate: the smallest of the address-space limit less the
/// address space mapped now, the cgroup's limit less its usage, and the available memory.
pub fn budget() -> Budget {
    let mut best = Budget {
        bytes: u64::MAX,
        limit: Limit::None,
    };
    for (limit, bytes) in [
        (Limit::AddressSpace, address_space_left()),
        (Limit::Cgroup, cgroup_left()),
        (Limit::Available, available()),
    ] {
        if let Some(b) = bytes
            && b < best.bytes
        {
            best = Budget { bytes: b, limit };
        }
    }
    best
}

/// Checks that `needed` bytes for `what` fit the [`budget`].
///
/// # Errors
/// [`MemoryError`] with the bytes needed and left.
pub fn check(what: &'static str, needed: u64) -> Result<(), MemoryError> {
    let budget = budget();
    if needed <= budget.bytes {
        Ok(())
    } else {
        Err(MemoryError {
            what,
            needed,
            budget,
        })
    }
}

/// `count × each` bytes, saturating (so that an overflowing size is refused, not wrapped).
pub fn times(count: u64, each: u64) -> u64 {
    count.saturating_mul(each)
}

/// The address space the process may still map: `RLIMIT_AS` less `VmSize`.
#[cfg(unix)]
fn address_space_left() -> Option<u64> {
    let limit = rustix::process::getrlimit(rustix::process::Resource::As).current?;
    let used = status_kib("VmSize:").unwrap_or(0).saturating_mul(1024);
    Some(limit.saturating_sub(used))
}

#[cfg(not(unix))]
fn address_space_left() -> Option<u64> {
    None
}

/// A `kB` field of `/proc/self/status`, in KiB.
fn status_kib(field: &str) -> Option<u64> {
    kib_field(&std::fs::read_to_string("/proc/self/status").ok()?, field)
}

/// `MemAvailable` of `/proc/meminfo`, in bytes.
fn available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    kib_field(&text, "MemAvailable:").map(|k| k.saturating_mul(1024))
}

/// The number after `field` on its line of `text` (a `/proc` table in kB).
fn kib_field(text: &str, field: &str) -> Option<u64> {
    text.lines()
        .find_map(|l| l.strip_prefix(field))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|n| n.parse().ok())
}

/// The cgroup limit less its usage, for the process's own cgroup (v2, else v1).
fn cgroup_left() -> Option<u64> {
    let groups = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    let read =
        |path: String| -> Option<u64> { std::fs::read_to_string(path).ok()?.trim().parse().ok() };
    for line in groups.lines() {
        let mut parts = line.splitn(3, ':');
        let (_, controllers, path) = (parts.next()?, parts.next()?, parts.next()?);
        let path = path.trim_end_matches('/');
        let (limit, usage) = if controllers.is_empty() {
            (
                read(format!("/sys/fs/cgroup{path}/memory.max"))
                    .or_else(|| read("/sys/fs/cgroup/memory.max".into())),
                read(format!("/sys/fs/cgroup{path}/memory.current"))
                    .or_else(|| read("/sys/fs/cgroup/memory.current".into())),
            )
        } else if controllers.split(',').any(|c| c == "memory") {
            (
                read(format!("/sys/fs/cgroup/memory{path}/memory.limit_in_bytes"))
                    .or_else(|| read("/sys/fs/cgroup/memory/memory.limit_in_bytes".into())),
                read(format!("/sys/fs/cgroup/memory{path}/memory.usage_in_bytes"))
                    .or_else(|| read("/sys/fs/cgroup/memory/memory.usage_in_bytes".into())),
            )
        } else {
            continue;
        };
        if let Some(limit) = limit {
            return Some(limit.saturating_sub(usage.unwrap_or(0)));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_read_as_people_write_them() {
        assert_eq!(bytes(512), "512 B");
        assert_eq!(bytes(3 << 20), "3.0 MiB");
        assert_eq!(bytes(u64::MAX), "1.68e7 TiB");
    }

    #[test]
    fn proc_fields_parse() {
        assert_eq!(
            kib_field("VmPeak:\t 10 kB\nVmSize:\t  2048 kB\n", "VmSize:"),
            Some(2048)
        );
        assert_eq!(kib_field("VmSize: x kB\n", "VmSize:"), None);
    }

    #[test]
    fn the_budget_is_below_what_the_machine_has() {
        let b = budget();
        assert!(b.bytes > 0);
        if let Some(avail) = available() {
            assert!(b.bytes <= avail);
        }
    }
}
