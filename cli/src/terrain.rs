//! What every input format is read into: points with an optional z, rings, breaklines and
//! hole seeds, plus enough provenance (vertex numbers, file lines, segment numbers) to name
//! an item of the file when the core reports a problem with it.
//!
//! Segments (Triangle's `.poly`) are assembled into polylines by [`assemble`].

use std::collections::{HashMap, VecDeque};

use islets::{Input, PolylineSet};

use crate::crs::Crs;

/// How many points of one ASPRS class a LAS file held, and how many of them the filters
/// (`--classes`, `--returns`) kept.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClassCount {
    /// The ASPRS class (2 ground, 9 water, ...).
    pub class: u8,
    /// Points of this class in the file.
    pub read: u64,
    /// Of those, the points kept.
    pub kept: u64,
}

/// Where one edge of a polyline came from.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EdgeRef {
    /// How the file names it, e.g. `segment 17`.
    pub label: String,
    /// Its line in the file (0 = unknown).
    pub line: usize,
}

/// Where one ring or breakline came from.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Origin {
    /// How the file names the polyline, e.g. `marker 4: segments 13-16`.
    pub label: String,
    /// One entry per edge (edge `i` joins vertices `i` and `i + 1`; a ring's last edge
    /// closes it). May be empty when edges have no names of their own.
    pub edges: Vec<EdgeRef>,
    /// The line where the polyline starts (0 = unknown).
    pub line: usize,
}

/// Terrain as read from a file: the core's input plus z and provenance.
#[derive(Clone, Debug, Default)]
pub struct Terrain {
    /// The file it came from (for messages).
    pub name: String,
    /// `(x, y)` of every point, in file order.
    pub points: Vec<[f64; 2]>,
    /// `z` of every point (`NaN` where the file gives none).
    pub z: Vec<f64>,
    /// Whether the file gave z values at all.
    pub has_z: bool,
    /// The file's own number for every point (Triangle's 0- or 1-based numbering).
    pub ids: Vec<i64>,
    /// The number of the first point (0 or 1).
    pub base: i64,
    /// File line of every point (0 = unknown).
    pub lines: Vec<usize>,
    /// Closed rings, by point index, without a repeated closing point.
    pub rings: Vec<Vec<u32>>,
    /// Provenance of each ring.
    pub ring_origin: Vec<Origin>,
    /// Open breaklines, by point index.
    pub breaklines: Vec<Vec<u32>>,
    /// Provenance of each breakline.
    pub breakline_origin: Vec<Origin>,
    /// Hole seeds (used by the hole-seed domain).
    pub hole_seeds: Vec<[f64; 2]>,
    /// File line of every hole seed.
    pub hole_lines: Vec<usize>,
    /// Zero-length segments that were dropped (they constrain nothing).
    pub dropped_segments: usize,
    /// The coordinate reference system, when the file names one.
    pub crs: Option<Crs>,
    /// Per ASPRS class, the points read and kept (LAS input; empty for other formats).
    pub classes: Vec<ClassCount>,
}

impl Terrain {
    /// An empty terrain read from `name`, numbering points from `base`.
    pub fn new(name: &str, base: i64) -> Self {
        Terrain {
            name: name.to_string(),
            base,
            ..Terrain::default()
        }
    }

    /// Appends a point and returns its index.
    pub fn push_point(&mut self, xy: [f64; 2], z: Option<f64>, line: usize) -> u32 {
        let i = self.points.len();
        self.points.push(xy);
        self.z.push(z.unwrap_or(f64::NAN));
        self.has_z |= z.is_some();
        self.ids.push(self.base + i as i64);
        self.lines.push(line);
        i as u32
    }

    /// The polyline sets the core wants.
    pub fn polyline_sets(&self) -> (PolylineSet, PolylineSet) {
        (
            PolylineSet::from_slices(&self.rings),
            PolylineSet::from_slices(&self.breaklines),
        )
    }

    /// Borrows `self` and the sets from [`Terrain::polyline_sets`] as the core's input.
    pub fn input<'a>(&'a self, rings: &'a PolylineSet, breaklines: &'a PolylineSet) -> Input<'a> {
        Input {
            points: &self.points,
            rings: rings.as_polylines(),
            breaklines: breaklines.as_polylines(),
            hole_seeds: &self.hole_seeds,
            // Heights for the added points; none when the file has none.
            z: if self.has_z { &self.z } else { &[] },
        }
    }

    /// The file's vertex number of point `i`.
    pub fn id(&self, i: u32) -> i64 {
        self.ids
            .get(i as usize)
            .copied()
            .unwrap_or(self.base + i as i64)
    }

    /// Appends `other`'s points, rings and breaklines. A point of `other` with the same
    /// `(x, y)` as an existing point is shared (taking `other`'s z when `self` has none).
    pub fn merge(&mut self, other: &Terrain) {
        let mut at: HashMap<(u64, u64), u32> = HashMap::with_capacity(self.points.len());
        for (i, p) in self.points.iter().enumerate() {
            at.entry(key(*p)).or_insert(i as u32);
        }
        let mut map = Vec::with_capacity(other.points.len());
        for (j, p) in other.points.iter().enumerate() {
            let z = other.z[j];
            let i = match at.get(&key(*p)) {
                Some(&i) => {
                    if self.z[i as usize].is_nan() && !z.is_nan() {
                        self.z[i as usize] = z;
                        self.has_z = true;
                    }
                    i
                }
                None => {
                    let line = other.lines.get(j).copied().unwrap_or(0);
                    let i = self.push_point(*p, (!z.is_nan()).then_some(z), line);
                    at.insert(key(*p), i);
                    i
                }
            };
            map.push(i);
        }
        let relabel = |o: &Origin| Origin {
            label: format!("{} {}", other.name, o.label),
            ..o.clone()
        };
        for (r, o) in other.rings.iter().zip(&other.ring_origin) {
            self.rings
                .push(r.iter().map(|&v| map[v as usize]).collect());
            self.ring_origin.push(relabel(o));
        }
        for (b, o) in other.breaklines.iter().zip(&other.breakline_origin) {
            self.breaklines
                .push(b.iter().map(|&v| map[v as usize]).collect());
            self.breakline_origin.push(relabel(o));
        }
        self.hole_seeds.extend_from_slice(&other.hole_seeds);
        self.hole_lines.extend_from_slice(&other.hole_lines);
        if self.crs.is_none() {
            self.crs = other.crs.clone();
        }
    }
}

/// Bit pattern of a point, for exact equality (with `-0.0 == 0.0`).
pub fn key(p: [f64; 2]) -> (u64, u64) {
    ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits())
}

/// One input segment of a PSLG.
#[derive(Clone, Debug)]
pub struct Seg {
    /// First endpoint (point index).
    pub a: u32,
    /// Second endpoint (point index).
    pub b: u32,
    /// Segments of the same group are assembled together (Triangle's boundary marker).
    pub group: Option<i64>,
    /// The file's number for the segment.
    pub number: i64,
    /// Its line in the file.
    pub line: usize,
}

/// A polyline built from segments: its vertices and, per edge, the segment it came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chain {
    /// Point indices (a ring does not repeat its first point).
    pub vertices: Vec<u32>,
    /// Index into the segment list of each edge.
    pub edges: Vec<usize>,
}

/// Rings and breaklines assembled from segments.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Assembled {
    /// Closed loops.
    pub rings: Vec<Chain>,
    /// Open chains.
    pub breaklines: Vec<Chain>,
    /// Zero-length segments (dropped).
    pub dropped: usize,
}

/// Assembles segments into rings and breaklines, one group (marker) at a time, groups in
/// order of first appearance; `points` gives the geometry used at junctions.
///
/// Within a group: first the trees hanging off the graph are pruned (repeatedly remove a
/// vertex of degree 1): their edges become breaklines, as maximal chains. What remains has
/// no vertex of degree 1 and is cut into simple cycles by walking it and cutting off a
/// cycle whenever the walk comes back to a vertex already on its path; cycles become
/// rings. A connected piece that is one simple loop is walked from its first segment in
/// file order, so edge `i` of the ring is the piece's `i`-th segment. A piece with
/// junctions (vertices of degree 3 or more) is walked first along its outer boundary,
/// from its lowest vertex, always taking the next edge clockwise (the outer face on the
/// left): so the outer loop becomes a ring and a path across it (a theta) a breakline,
/// as even-odd nesting of the loops would have it; loops touching at a vertex come out
/// as separate rings. A walk stuck at a vertex of odd degree leaves an open chain, a
/// breakline. A segment given twice gives a 2-cycle, which is passed on as two
/// breaklines so that the core reports the overlap.
pub fn assemble(segs: &[Seg], points: &[[f64; 2]]) -> Assembled {
    let mut out = Assembled::default();
    let mut groups: Vec<(Option<i64>, Vec<usize>)> = Vec::new();
    let mut group_of: HashMap<Option<i64>, usize> = HashMap::new();
    for (i, s) in segs.iter().enumerate() {
        if s.a == s.b {
            out.dropped += 1;
            continue;
        }
        let g = *group_of.entry(s.group).or_insert_with(|| {
            groups.push((s.group, Vec::new()));
            groups.len() - 1
        });
        groups[g].1.push(i);
    }
    for (_, idx) in &groups {
        Group::new(segs, idx, points).assemble(&mut out);
    }
    out
}

/// One group of segments being assembled; edges are positions `k` in `idx`.
struct Group<'a> {
    segs: &'a [Seg],
    idx: &'a [usize],
    points: &'a [[f64; 2]],
    /// Edges at each vertex, in file order.
    adj: HashMap<u32, Vec<usize>>,
    /// Vertices in order of first appearance.
    order: Vec<u32>,
}

impl<'a> Group<'a> {
    fn new(segs: &'a [Seg], idx: &'a [usize], points: &'a [[f64; 2]]) -> Self {
        let mut adj: HashMap<u32, Vec<usize>> = HashMap::new();
        let mut order = Vec::new();
        for (k, &s) in idx.iter().enumerate() {
            for v in [segs[s].a, segs[s].b] {
                adj.entry(v)
                    .or_insert_with(|| {
                        order.push(v);
                        Vec::new()
                    })
                    .push(k);
            }
        }
        Group {
            segs,
            idx,
            points,
            adj,
            order,
        }
    }

    fn other(&self, k: usize, v: u32) -> u32 {
        let s = &self.segs[self.idx[k]];
        if s.a == v {
            s.b
        } else {
            s.a
        }
    }

    fn unused(&self, v: u32, used: &[bool]) -> impl Iterator<Item = usize> + '_ {
        let list: &[usize] = self.adj.get(&v).map_or(&[], |l| l.as_slice());
        let used: Vec<bool> = list.iter().map(|&k| used[k]).collect();
        list.iter().zip(used).filter(|(_, u)| !u).map(|(&k, _)| k)
    }

    fn angle(&self, from: u32, to: u32) -> f64 {
        let (p, q) = (self.point(from), self.point(to));
        (q[1] - p[1]).atan2(q[0] - p[0])
    }

    fn point(&self, v: u32) -> [f64; 2] {
        self.points.get(v as usize).copied().unwrap_or([0.0; 2])
    }

    fn assemble(&self, out: &mut Assembled) {
        let n = self.idx.len();
        // Prune trees.
        let mut tree = vec![false; n];
        let mut deg: HashMap<u32, usize> = self.adj.iter().map(|(&v, l)| (v, l.len())).collect();
        let mut queue: VecDeque<u32> = self.order.iter().copied().filter(|v| deg[v] == 1).collect();
        while let Some(v) = queue.pop_front() {
            if deg[&v] != 1 {
                continue;
            }
            let Some(k) = self.unused(v, &tree).next() else {
                continue;
            };
            tree[k] = true;
            let w = self.other(k, v);
            for x in [v, w] {
                if let Some(d) = deg.get_mut(&x) {
                    *d -= 1;
                    if x == w && *d == 1 {
                        queue.push_back(w);
                    }
                }
            }
        }
        // Connected pieces of what is left (union-find over its edges).
        let mut parent: HashMap<u32, u32> = HashMap::new();
        fn find(parent: &mut HashMap<u32, u32>, v: u32) -> u32 {
            let mut r = v;
            while let Some(&p) = parent.get(&r) {
                if p == r {
                    break;
                }
                r = p;
            }
            parent.insert(v, r);
            r
        }
        for k in (0..n).filter(|&k| !tree[k]) {
            let s = &self.segs[self.idx[k]];
            parent.entry(s.a).or_insert(s.a);
            parent.entry(s.b).or_insert(s.b);
            let (ra, rb) = (find(&mut parent, s.a), find(&mut parent, s.b));
            parent.insert(ra, rb);
        }
        let mut used = tree.clone();
        let mut pieces: Vec<u32> = Vec::new();
        let mut lowest: HashMap<u32, u32> = HashMap::new();
        let mut junction: HashMap<u32, bool> = HashMap::new();
        for k in (0..n).filter(|&k| !tree[k]) {
            let a = self.segs[self.idx[k]].a;
            let r = find(&mut parent, a);
            if !lowest.contains_key(&r) {
                pieces.push(r);
            }
            for v in [a, self.segs[self.idx[k]].b] {
                let low = lowest.entry(r).or_insert(v);
                let (p, q) = (self.point(v), self.point(*low));
                if (p[1], p[0]) < (q[1], q[0]) {
                    *low = v;
                }
                if self.unused(v, &used).count() > 2 {
                    junction.insert(r, true);
                }
            }
        }
        let mut first_edge: HashMap<u32, usize> = HashMap::new();
        for k in (0..n).rev().filter(|&k| !tree[k]) {
            let r = find(&mut parent, self.segs[self.idx[k]].a);
            first_edge.insert(r, k);
        }
        for r in pieces {
            if junction.get(&r).copied().unwrap_or(false) {
                let v = lowest[&r];
                // Leave the lowest vertex by its edge of largest angle: the outer face is
                // then on the left.
                let k = self.unused(v, &used).max_by(|&a, &b| {
                    let (ta, tb) = (
                        self.angle(v, self.other(a, v)),
                        self.angle(v, self.other(b, v)),
                    );
                    ta.total_cmp(&tb)
                });
                self.walk(v, k, &mut used, out, true);
            } else {
                let k = first_edge[&r];
                self.walk(self.segs[self.idx[k]].a, Some(k), &mut used, out, true);
            }
        }
        // What the walks above left: paths between junctions (odd vertices first).
        let odd: Vec<u32> = self
            .order
            .iter()
            .copied()
            .filter(|&v| self.unused(v, &used).count() % 2 == 1)
            .collect();
        for v in odd.into_iter().chain(self.order.iter().copied()) {
            self.walk(v, None, &mut used, out, true);
        }
        // Chains of the trees, from their leaves.
        let mut used: Vec<bool> = tree.iter().map(|t| !t).collect();
        let leaves: Vec<u32> = self
            .order
            .iter()
            .copied()
            .filter(|&v| self.unused(v, &used).count() == 1)
            .collect();
        for v in leaves.into_iter().chain(self.order.iter().copied()) {
            self.walk(v, None, &mut used, out, false);
        }
    }

    /// Walks from `s` until no edge is left there, `first` being the first edge taken.
    fn walk(
        &self,
        s: u32,
        first: Option<usize>,
        used: &mut [bool],
        out: &mut Assembled,
        turn: bool,
    ) {
        let mut first = first;
        while self.unused(s, used).next().is_some() {
            let mut pv = vec![s];
            let mut pe: Vec<usize> = Vec::new();
            let mut pos: HashMap<u32, usize> = HashMap::from([(s, 0)]);
            loop {
                let cur = pv[pv.len() - 1];
                let next = first.take().or_else(|| {
                    let mut cands = self.unused(cur, used).peekable();
                    let k0 = cands.next()?;
                    if cands.peek().is_none() || !turn || pv.len() < 2 {
                        return Some(k0);
                    }
                    // The next edge clockwise from the way back.
                    let back = self.angle(cur, pv[pv.len() - 2]);
                    let tau = std::f64::consts::TAU;
                    let cw = |k: usize| {
                        let d = (back - self.angle(cur, self.other(k, cur))).rem_euclid(tau);
                        if d == 0.0 {
                            tau
                        } else {
                            d
                        }
                    };
                    std::iter::once(k0)
                        .chain(cands)
                        .min_by(|&a, &b| cw(a).total_cmp(&cw(b)))
                });
                let Some(k) = next else {
                    if !pe.is_empty() {
                        out.breaklines.push(Chain {
                            vertices: pv,
                            edges: pe.iter().map(|&k| self.idx[k]).collect(),
                        });
                    }
                    break;
                };
                used[k] = true;
                let w = self.other(k, cur);
                if let Some(&p) = pos.get(&w) {
                    let vertices: Vec<u32> = pv[p..].to_vec();
                    let mut edges: Vec<usize> = pe[p..].iter().map(|&k| self.idx[k]).collect();
                    edges.push(self.idx[k]);
                    for v in &pv[p + 1..] {
                        pos.remove(v);
                    }
                    pv.truncate(p + 1);
                    pe.truncate(p);
                    if vertices.len() >= 3 {
                        out.rings.push(Chain { vertices, edges });
                    } else {
                        // A segment given twice: two breaklines, so the overlap is reported.
                        let (a, b) = (vertices[0], vertices[vertices.len() - 1]);
                        for e in edges {
                            out.breaklines.push(Chain {
                                vertices: vec![a, b],
                                edges: vec![e],
                            });
                        }
                    }
                } else {
                    pos.insert(w, pv.len());
                    pv.push(w);
                    pe.push(k);
                }
            }
        }
    }
}

/// Compresses sorted numbers into ranges: `1-4, 7, 9-10`.
pub fn ranges(nums: &[i64]) -> String {
    let mut sorted = nums.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < sorted.len() {
        let mut j = i;
        while j + 1 < sorted.len() && sorted[j + 1] == sorted[j] + 1 {
            j += 1;
        }
        parts.push(if j == i {
            sorted[i].to_string()
        } else {
            format!("{}-{}", sorted[i], sorted[j])
        });
        i = j + 1;
    }
    parts.join(", ")
}

/// Turns assembled chains into the terrain's rings and breaklines, with provenance.
pub fn add_assembled(t: &mut Terrain, segs: &[Seg], asm: Assembled) {
    let origin = |c: &Chain| {
        let nums: Vec<i64> = c.edges.iter().map(|&e| segs[e].number).collect();
        let group = segs[c.edges[0]].group;
        let what = if nums.len() == 1 {
            format!("segment {}", nums[0])
        } else {
            format!("segments {}", ranges(&nums))
        };
        Origin {
            label: match group {
                Some(m) => format!("{what} (marker {m})"),
                None => what,
            },
            edges: c
                .edges
                .iter()
                .map(|&e| EdgeRef {
                    label: format!("segment {}", segs[e].number),
                    line: segs[e].line,
                })
                .collect(),
            line: c.edges.iter().map(|&e| segs[e].line).min().unwrap_or(0),
        }
    };
    for c in &asm.rings {
        t.ring_origin.push(origin(c));
        t.rings.push(c.vertices.clone());
    }
    for c in &asm.breaklines {
        t.breakline_origin.push(origin(c));
        t.breaklines.push(c.vertices.clone());
    }
    t.dropped_segments += asm.dropped;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segs(list: &[(u32, u32, Option<i64>)]) -> Vec<Seg> {
        list.iter()
            .enumerate()
            .map(|(i, &(a, b, group))| Seg {
                a,
                b,
                group,
                number: i as i64 + 1,
                line: i + 1,
            })
            .collect()
    }

    /// Points on a 3x3 grid, index = 3 * row + column, and a few more.
    fn pts() -> Vec<[f64; 2]> {
        (0..12).map(|i| [(i % 3) as f64, (i / 3) as f64]).collect()
    }

    #[test]
    fn theta_keeps_outer_loop() {
        // The square 0-2-8-6 with a path 1-4-7 across it.
        let s = segs(&[
            (0, 1, None),
            (1, 2, None),
            (2, 5, None),
            (5, 8, None),
            (8, 7, None),
            (7, 6, None),
            (6, 3, None),
            (3, 0, None),
            (1, 4, None),
            (4, 7, None),
        ]);
        let a = assemble(&s, &pts());
        assert_eq!(a.rings.len(), 1);
        assert_eq!(a.rings[0].vertices.len(), 8);
        assert_eq!(a.breaklines.len(), 1);
        assert_eq!(a.breaklines[0].vertices.len(), 3);
    }

    #[test]
    fn loop_in_file_order() {
        let s = segs(&[(0, 1, None), (1, 2, None), (2, 3, None), (3, 0, None)]);
        let a = assemble(&s, &pts());
        assert_eq!(a.rings.len(), 1);
        assert_eq!(a.rings[0].vertices, vec![0, 1, 2, 3]);
        assert_eq!(a.rings[0].edges, vec![0, 1, 2, 3]);
        assert!(a.breaklines.is_empty());
    }

    #[test]
    fn lollipop_gives_ring_and_tail() {
        // A triangle 0-1-2 with a tail 2-3-4, listed tail first.
        let s = segs(&[
            (4, 3, None),
            (3, 2, None),
            (0, 1, None),
            (1, 2, None),
            (2, 0, None),
        ]);
        let a = assemble(&s, &pts());
        assert_eq!(a.rings.len(), 1);
        assert_eq!(a.rings[0].vertices.len(), 3);
        assert_eq!(a.breaklines.len(), 1);
        assert_eq!(a.breaklines[0].vertices, vec![4, 3, 2]);
    }

    #[test]
    fn groups_are_separate_and_open_groups_are_breaklines() {
        let s = segs(&[
            (0, 1, Some(1)),
            (1, 2, Some(1)),
            (2, 0, Some(1)),
            (3, 4, Some(2)),
            (4, 5, Some(2)),
            (5, 3, Some(3)),
        ]);
        let a = assemble(&s, &pts());
        assert_eq!(a.rings.len(), 1);
        assert_eq!(a.breaklines.len(), 2);
    }

    #[test]
    fn touching_loops_split_and_doubles_reported() {
        // Two triangles sharing vertex 0, then a doubled segment 5-6.
        let s = segs(&[
            (0, 1, None),
            (1, 2, None),
            (2, 0, None),
            (0, 3, None),
            (3, 4, None),
            (4, 0, None),
            (5, 6, None),
            (6, 5, None),
            (7, 7, None),
        ]);
        let a = assemble(&s, &pts());
        assert_eq!(a.rings.len(), 2);
        assert_eq!(a.breaklines.len(), 2);
        assert_eq!(a.dropped, 1);
    }

    #[test]
    fn ranges_compress() {
        assert_eq!(ranges(&[4, 1, 2, 3, 7, 9, 10]), "1-4, 7, 9-10");
    }
}
