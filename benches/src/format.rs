//! The binary input file that every peer reads before its timed region.
//!
//! All numbers little-endian:
//! ```text
//! magic   8 bytes  "ISLB0001"
//! u64     n_points
//! u64     n_rings
//! u64     n_ring_indices      (sum of ring lengths)
//! u64     n_seeds             (hole seeds, for Triangle)
//! f64     x, y                n_points times
//! u32     ring_starts         n_rings + 1 entries (0 first, n_ring_indices last)
//! u32     ring_indices        0-based point indices; rings implicitly closed
//! u32     ring_depth          n_rings entries: nesting depth if known (0 outer boundary,
//!                             1 islet, 2 island in an islet, ...), u32::MAX if unknown
//! f64     sx, sy              n_seeds times: one point strictly inside each hole
//! ```
//! An input with breaklines (open polylines: constraints that bound nothing) is an
//! `ISLB0002` file: the same with two more header fields after `n_seeds` and two more
//! arrays at the end:
//! ```text
//! magic   8 bytes  "ISLB0002"
//! u64     n_points, n_rings, n_ring_indices, n_seeds   (as above)
//! u64     n_breaklines
//! u64     n_breakline_indices (sum of breakline lengths)
//! ...                         points, rings, depths and seeds as above, then
//! u32     breakline_starts    n_breaklines + 1 entries
//! u32     breakline_indices   0-based point indices
//! ```
//! Inputs without breaklines are still written as `ISLB0001`, byte for byte as before.
//! The readers are `read` here, `peer_triangle.py` and `cgal_cdt.cpp`.

use std::io::{self, Read, Write};

pub const MAGIC: &[u8; 8] = b"ISLB0001";
pub const MAGIC_BREAKLINES: &[u8; 8] = b"ISLB0002";
pub const UNKNOWN_DEPTH: u32 = u32::MAX;

#[derive(Clone, Debug, Default)]
pub struct BenchInput {
    pub points: Vec<[f64; 2]>,
    pub ring_starts: Vec<u32>,
    pub ring_indices: Vec<u32>,
    pub ring_depth: Vec<u32>,
    pub seeds: Vec<[f64; 2]>,
    /// Breakline starts (empty, or one more than the number of breaklines).
    pub breakline_starts: Vec<u32>,
    pub breakline_indices: Vec<u32>,
}

impl BenchInput {
    pub fn n_rings(&self) -> usize {
        self.ring_starts.len().saturating_sub(1)
    }

    pub fn ring(&self, k: usize) -> &[u32] {
        &self.ring_indices[self.ring_starts[k] as usize..self.ring_starts[k + 1] as usize]
    }

    /// Starts a new ring; `push_ring_point` appends to it.
    pub fn begin_ring(&mut self, depth: u32) {
        if self.ring_starts.is_empty() {
            self.ring_starts.push(0);
        }
        self.ring_starts.push(self.ring_indices.len() as u32);
        self.ring_depth.push(depth);
    }

    pub fn push_ring_point(&mut self, p: [f64; 2]) {
        self.ring_indices.push(self.points.len() as u32);
        self.points.push(p);
        *self.ring_starts.last_mut().unwrap() = self.ring_indices.len() as u32;
    }

    pub fn n_breaklines(&self) -> usize {
        self.breakline_starts.len().saturating_sub(1)
    }

    /// Adds a breakline through new points `pts`.
    pub fn push_breakline(&mut self, pts: &[[f64; 2]]) {
        if self.breakline_starts.is_empty() {
            self.breakline_starts.push(0);
        }
        for p in pts {
            self.breakline_indices.push(self.points.len() as u32);
            self.points.push(*p);
        }
        self.breakline_starts
            .push(self.breakline_indices.len() as u32);
    }

    /// Constraint segments (a, b), one per ring edge, closing each ring.
    pub fn segments(&self) -> Vec<[usize; 2]> {
        let mut segs = Vec::with_capacity(self.ring_indices.len());
        for k in 0..self.n_rings() {
            let r = self.ring(k);
            for i in 0..r.len() {
                segs.push([r[i] as usize, r[(i + 1) % r.len()] as usize]);
            }
        }
        segs
    }

    pub fn write(&self, w: &mut impl Write) -> io::Result<()> {
        let breaklines = self.n_breaklines() > 0;
        w.write_all(if breaklines { MAGIC_BREAKLINES } else { MAGIC })?;
        let mut header = vec![
            self.points.len(),
            self.n_rings(),
            self.ring_indices.len(),
            self.seeds.len(),
        ];
        if breaklines {
            header.extend([self.n_breaklines(), self.breakline_indices.len()]);
        }
        for n in header {
            w.write_all(&(n as u64).to_le_bytes())?;
        }
        let mut buf = Vec::with_capacity(self.points.len() * 16 + self.ring_indices.len() * 4 + 64);
        for p in &self.points {
            buf.extend_from_slice(&p[0].to_le_bytes());
            buf.extend_from_slice(&p[1].to_le_bytes());
        }
        let starts: Vec<u32> = if self.ring_starts.is_empty() {
            vec![0]
        } else {
            self.ring_starts.clone()
        };
        for v in starts
            .iter()
            .chain(&self.ring_indices)
            .chain(&self.ring_depth)
        {
            buf.extend_from_slice(&v.to_le_bytes());
        }
        for p in &self.seeds {
            buf.extend_from_slice(&p[0].to_le_bytes());
            buf.extend_from_slice(&p[1].to_le_bytes());
        }
        if breaklines {
            for v in self.breakline_starts.iter().chain(&self.breakline_indices) {
                buf.extend_from_slice(&v.to_le_bytes());
            }
        }
        w.write_all(&buf)
    }

    pub fn read(r: &mut impl Read) -> io::Result<Self> {
        let mut bytes = Vec::new();
        r.read_to_end(&mut bytes)?;
        let bad = |m: &str| io::Error::new(io::ErrorKind::InvalidData, m.to_string());
        let breaklines = bytes.len() >= 56 && &bytes[..8] == MAGIC_BREAKLINES;
        if !breaklines && (bytes.len() < 40 || &bytes[..8] != MAGIC) {
            return Err(bad("not an ISLB0001 or ISLB0002 file"));
        }
        let u64_at = |o: usize| u64::from_le_bytes(bytes[o..o + 8].try_into().unwrap()) as usize;
        let (np, nr, ni, ns) = (u64_at(8), u64_at(16), u64_at(24), u64_at(32));
        let (nb, nbi) = if breaklines {
            (u64_at(40), u64_at(48))
        } else {
            (0, 0)
        };
        let mut o = if breaklines { 56 } else { 40 };
        let tail = if breaklines { 4 * (nb + 1 + nbi) } else { 0 };
        let need = o + 16 * np + 4 * (nr + 1 + ni + nr) + 16 * ns + tail;
        if bytes.len() != need {
            return Err(bad("ISLB file has the wrong length"));
        }
        let f64s = |count: usize, o: &mut usize| -> Vec<[f64; 2]> {
            let v = (0..count)
                .map(|i| {
                    let a = *o + 16 * i;
                    [
                        f64::from_le_bytes(bytes[a..a + 8].try_into().unwrap()),
                        f64::from_le_bytes(bytes[a + 8..a + 16].try_into().unwrap()),
                    ]
                })
                .collect();
            *o += 16 * count;
            v
        };
        let points = f64s(np, &mut o);
        let u32s = |count: usize, o: &mut usize| -> Vec<u32> {
            let v = (0..count)
                .map(|i| u32::from_le_bytes(bytes[*o + 4 * i..*o + 4 * i + 4].try_into().unwrap()))
                .collect();
            *o += 4 * count;
            v
        };
        let mut ring_starts = u32s(nr + 1, &mut o);
        let ring_indices = u32s(ni, &mut o);
        let ring_depth = u32s(nr, &mut o);
        let seeds = f64s(ns, &mut o);
        if nr == 0 {
            ring_starts.clear();
        }
        let (breakline_starts, breakline_indices) = if breaklines {
            (u32s(nb + 1, &mut o), u32s(nbi, &mut o))
        } else {
            (Vec::new(), Vec::new())
        };
        Ok(BenchInput {
            points,
            ring_starts,
            ring_indices,
            ring_depth,
            seeds,
            breakline_starts,
            breakline_indices,
        })
    }
}
