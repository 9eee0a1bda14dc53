//! The LandXML writer streams: writing a surface of a million points (some 150 MB of
//! XML) to a sink that only counts bytes raises the process's peak memory by a small,
//! fixed amount. A test binary of its own, so that no other test shares the process.

use std::io::{self, Write};

use islets_cli::run::Tin;
use islets_cli::write::{self, OutFormat, Settings};
use islets_cli::Terrain;

/// Counts what is written, keeps nothing.
struct Count(u64);

impl Write for Count {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len() as u64;
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// A field of /proc/self/status, in kB.
fn status_kb(key: &str) -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    s.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(':'))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no {key} in /proc/self/status"))
}

/// An `n` by `n` grid of points with z, two triangles a cell (counter-clockwise), and a
/// ring along the grid's edge.
fn grid(n: u32) -> (Terrain, Tin) {
    let mut t = Terrain::new("grid.xyz", 1);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (
                f64::from(i) * 0.5 + 600_000.0,
                f64::from(j) * 0.5 + 5_800_000.0,
            );
            t.push_point([x, y], Some(f64::from((i * 7 + j * 3) % 50) * 0.1), 0);
        }
    }
    let v = |i: u32, j: u32| j * n + i;
    let mut triangles = Vec::with_capacity(2 * (n as usize - 1).pow(2));
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let mut ring: Vec<u32> = (0..n - 1).map(|i| v(i, 0)).collect();
    ring.extend((0..n - 1).map(|j| v(n - 1, j)));
    ring.extend((1..n).rev().map(|i| v(i, n - 1)));
    ring.extend((1..n).rev().map(|j| v(0, j)));
    t.rings.push(ring);
    let count = triangles.len();
    let tin = Tin {
        triangles,
        regions: vec![0; count],
        depths: vec![0; count],
        ..Tin::default()
    };
    (t, tin)
}

#[cfg(target_os = "linux")]
#[test]
fn writing_a_million_points_takes_no_memory_of_its_own() {
    let (t, tin) = grid(1000);
    // Reset the peak to what is resident now (Linux 4.0 and later); where that is not
    // allowed the peak so far is the baseline, which the mesh above already set high.
    let reset = std::fs::write("/proc/self/clear_refs", "5").is_ok();
    let before = if reset {
        status_kb("VmRSS")
    } else {
        status_kb("VmHWM")
    };
    let mut sink = Count(0);
    write::write(
        &mut sink,
        OutFormat::Landxml,
        &t,
        &tin,
        &Settings {
            keep_islets: false,
            cell: None,
        },
    )
    .expect("writes");
    let peak = status_kb("VmHWM");
    let grew_mb = peak.saturating_sub(before) as f64 / 1024.0;
    let written_mb = sink.0 as f64 / 1e6;
    eprintln!(
        "wrote {written_mb:.0} MB of LandXML; peak memory grew by {grew_mb:.1} MiB (peak reset: {reset})"
    );
    assert!(written_mb > 100.0, "{written_mb} MB");
    assert!(grew_mb < 16.0, "the writer held {grew_mb:.1} MiB");
}
