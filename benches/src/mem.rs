//! Resident memory of this process, from /proc/self/status (Linux).

fn status_kb(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines().find(|l| l.starts_with(key)).and_then(|l| {
        l[key.len()..]
            .trim()
            .trim_end_matches("kB")
            .trim()
            .parse()
            .ok()
    })
}

/// Current resident set, KiB.
pub fn rss_kb() -> u64 {
    status_kb("VmRSS:").unwrap_or(0)
}

/// Peak resident set so far, KiB.
pub fn peak_kb() -> u64 {
    status_kb("VmHWM:").unwrap_or(0)
}
