//! The half-edge arena: topology only, never coordinates.
//!
//! Triangle `t` owns half-edges `3t, 3t+1, 3t+2`, in counter-clockwise order:
//!
//! ```text
//!            c
//!           / \        e = 3t   : a -> b
//!    prev  /   \ next  next(e)  : b -> c   (3t+1)
//!         /  t  \      prev(e)  : c -> a   (3t+2)
//!        a ----> b
//!            e
//! ```
//!
//! `origin(e)` is the input index of the vertex `e` starts from, or [`GHOST`] for the
//! vertex at infinity: every convex-hull edge has a ghost triangle on its outer side, so
//! the mesh is closed and every half-edge has a twin. `twin(e)` holds the opposite
//! half-edge in its low 30 bits and two flags on top: [`CONSTRAINT`] (set on both halves
//! of a constraint edge) and [`INNER`] (set on the half of a ring edge whose triangle is
//! inside the ring). Invariants: `twin(twin(e)) == e`, `origin[twin(e)] == origin[next(e)]`.

use crate::topo::prefetch;

/// The vertex at infinity.
pub const GHOST: u32 = u32::MAX;
/// No half-edge.
pub const NONE: u32 = (1 << 30) - 1;
/// Flag: this edge is a constraint.
pub const CONSTRAINT: u32 = 1 << 31;
/// Flag: this half-edge's triangle lies inside the ring the edge belongs to.
pub const INNER: u32 = 1 << 30;
const INDEX: u32 = (1 << 30) - 1;

/// Next half-edge of the same triangle (counter-clockwise).
#[cfg_attr(not(feature = "compact"), inline(always))]
pub fn next(e: u32) -> u32 {
    // `e % 3 == 2`, as the divisibility test of `e + 1` (a multiply and a compare, where
    // the remainder takes a multiply, a shift and a subtraction).
    if (e + 1).is_multiple_of(3) {
        e - 2
    } else {
        e + 1
    }
}

/// Previous half-edge of the same triangle.
#[cfg_attr(not(feature = "compact"), inline(always))]
pub fn prev(e: u32) -> u32 {
    if e.is_multiple_of(3) {
        e + 2
    } else {
        e - 1
    }
}

/// The triangle that owns half-edge `e`.
#[cfg_attr(not(feature = "compact"), inline(always))]
pub fn tri(e: u32) -> u32 {
    e / 3
}

/// The arena over two slices of the workspace.
pub struct Mesh<'w> {
    /// `[origin, twin]` per half-edge: 8 bytes, one cache line holds a triangle and more.
    he: &'w mut [[u32; 2]],
    /// Triangles in use (ids `0 .. triangles`).
    pub triangles: u32,
}

// (Without features `resolve` and `refine` their methods are unused.)
#[cfg_attr(not(feature = "refine"), allow(dead_code))]
impl<'w> Mesh<'w> {
    pub fn new(he: &'w mut [[u32; 2]]) -> Self {
        Mesh { he, triangles: 0 }
    }

    /// The arena as plain words, for the spatial sort and the strips' build before the
    /// mesh holds a triangle.
    pub fn words(&mut self) -> &mut [u32] {
        self.he.as_flattened_mut()
    }

    /// Half-edge slots of the arena.
    pub fn capacity(&self) -> usize {
        self.he.len()
    }

    /// A copy of this mesh in `he` (which must hold its half-edges).
    pub fn copy_into<'x>(&self, he: &'x mut [[u32; 2]]) -> Mesh<'x> {
        let used = 3 * self.triangles as usize;
        he[..used].copy_from_slice(&self.he[..used]);
        Mesh {
            he,
            triangles: self.triangles,
        }
    }

    /// The triangles in use cut at the ids `cuts` (increasing, at most `triangles`) into
    /// meshes of their own, each numbering its triangles from 0: for passes that read or
    /// rewrite each part on its own (the parallel land pass), which follow no twin.
    #[cfg(feature = "parallel")]
    pub fn parts(&mut self, cuts: &[u32]) -> std::vec::Vec<Mesh<'_>> {
        let mut parts = std::vec::Vec::with_capacity(cuts.len() + 1);
        let mut rest: &mut [[u32; 2]] = &mut self.he[..3 * self.triangles as usize];
        let mut start = 0u32;
        for &cut in cuts.iter().chain(core::iter::once(&self.triangles)) {
            let (part, tail) = core::mem::take(&mut rest).split_at_mut(3 * (cut - start) as usize);
            parts.push(Mesh {
                he: part,
                triangles: cut - start,
            });
            rest = tail;
            start = cut;
        }
        parts
    }

    /// Entry `k` of the insertion order of `n` points, kept in the arena's last `n` words
    /// (see `delaunay::sort_order`) until the triangles fill them.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn order(&self, n: usize, k: usize) -> u32 {
        let w = 2 * self.he.len() - n + k;
        self.he[w / 2][w % 2]
    }

    /// Writes triangle `t`'s vertices as output triangle `i <= t` into words
    /// `3i .. 3i + 3` of the arena. Triangle `t` lives in words `6t .. 6t + 6` and is read
    /// first; the words written lie below `6t` when `t >= 1`, so a pass in arena order
    /// overwrites only triangles it has read.
    #[inline]
    pub fn pack(&mut self, i: usize, t: u32) {
        let tri = self.vertices(t);
        debug_assert!(i <= t as usize);
        let words = self.he.as_flattened_mut();
        words[3 * i..3 * i + 3].copy_from_slice(&tri);
    }

    /// [`pack`](Self::pack) of the run of triangles `s .. s + count` as output triangles
    /// `i .. i + count` (`i <= s`), one bounds check for the run: each triangle is read
    /// before a later one's words are written, as in `pack`.
    #[inline]
    pub fn pack_run(&mut self, i: usize, s: u32, count: usize) {
        let s = s as usize;
        debug_assert!(i <= s);
        let words = self.he.as_flattened_mut();
        let Some(words) = words.get_mut(..6 * (s + count)) else {
            return;
        };
        for j in 0..count {
            let src = 6 * (s + j);
            let tri = [words[src], words[src + 2], words[src + 4]];
            let dst = 3 * (i + j);
            words[dst..dst + 3].copy_from_slice(&tri);
        }
    }

    /// The vertices of the run of triangles `s .. s + out.len()` into `out`, in order.
    #[inline]
    pub fn write_run(&self, s: u32, out: &mut [[u32; 3]]) {
        let (triangles, _) = self.he.as_chunks::<3>();
        let s = s as usize;
        let Some(run) = triangles.get(s..s + out.len()) else {
            return;
        };
        for (slot, [a, b, c]) in out.iter_mut().zip(run) {
            *slot = [a[0], b[0], c[0]];
        }
    }

    /// The vertices of triangle `t`, counter-clockwise: the origins of `3t, 3t+1, 3t+2`
    /// (one bounds check for the three).
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn vertices(&self, t: u32) -> [u32; 3] {
        let (triangles, _) = self.he.as_chunks::<3>();
        let [a, b, c] = triangles[t as usize];
        [a[0], b[0], c[0]]
    }

    /// Hints the CPU to fetch triangle `t`'s half-edges (both ends: they may straddle a
    /// cache line); no effect on the result.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn prefetch(&self, t: u32) {
        let (triangles, _) = self.he.as_chunks::<3>();
        if let Some([first, _, last]) = triangles.get(t as usize) {
            prefetch::read(first);
            prefetch::read(last);
        }
    }

    /// Origin vertex of `e`.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn org(&self, e: u32) -> u32 {
        self.he[e as usize][0]
    }

    /// Destination vertex of `e`.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn dst(&self, e: u32) -> u32 {
        self.he[next(e) as usize][0]
    }

    /// The vertex opposite `e` in its triangle.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn apex(&self, e: u32) -> u32 {
        self.he[prev(e) as usize][0]
    }

    /// Opposite half-edge of `e`.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn twin(&self, e: u32) -> u32 {
        self.he[e as usize][1] & INDEX
    }

    /// The twin word of `e`: its twin's index and its flags.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn word(&self, e: u32) -> u32 {
        self.he[e as usize][1]
    }

    /// Flags of `e` ([`CONSTRAINT`], [`INNER`]).
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn flags(&self, e: u32) -> u32 {
        self.he[e as usize][1] & !INDEX
    }

    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn is_constraint(&self, e: u32) -> bool {
        self.he[e as usize][1] & CONSTRAINT != 0
    }

    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn is_inner(&self, e: u32) -> bool {
        self.he[e as usize][1] & INNER != 0
    }

    /// A ring edge: a constraint one of whose halves is inner (the constraint test comes
    /// first: it reads only `e`'s own word, and most edges are not constraints).
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn is_ring(&self, e: u32) -> bool {
        self.is_constraint(e) && (self.is_inner(e) || self.is_inner(self.twin(e)))
    }

    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn set_flags(&mut self, e: u32, flags: u32) {
        let w = &mut self.he[e as usize][1];
        *w |= flags;
    }

    /// Marks both halves of the edge of `e` as a constraint.
    pub fn constrain(&mut self, e: u32) {
        let t = self.twin(e);
        self.set_flags(e, CONSTRAINT);
        self.set_flags(t, CONSTRAINT);
    }

    /// Clears the constraint and inner flags of both halves of the edge of `e`.
    pub fn unconstrain(&mut self, e: u32) {
        let t = self.twin(e);
        for h in [e, t] {
            self.he[h as usize][1] &= INDEX;
        }
    }

    /// Clears every constraint and inner flag.
    pub fn clear_flags(&mut self) {
        let used = 3 * self.triangles as usize;
        for w in &mut self.he[..used] {
            w[1] &= INDEX;
        }
    }

    /// True when triangle `t` has the ghost vertex.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn is_ghost(&self, t: u32) -> bool {
        // One bounds check for the three words.
        let [a, b, c] = self.vertices(t);
        a == GHOST || b == GHOST || c == GHOST
    }

    /// Links `a` and `b` as twins, keeping each one's flags.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn link(&mut self, a: u32, b: u32) {
        let fa = self.he[a as usize][1] & !INDEX;
        let fb = self.he[b as usize][1] & !INDEX;
        self.he[a as usize][1] = fa | b;
        self.he[b as usize][1] = fb | a;
    }

    /// Writes origin and raw twin word (index and flags) of `e`, and points the twin back
    /// at `e`. The twin must be linked.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    fn put(&mut self, e: u32, org: u32, word: u32) {
        self.he[e as usize] = [org, word];
        self.relink(word, e);
    }

    /// Points the twin named by `word` (a half-edge's twin word) back at `e`, keeping the
    /// twin's flags.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    fn relink(&mut self, word: u32, e: u32) {
        let t = (word & INDEX) as usize;
        debug_assert_ne!(t, NONE as usize, "moving an unlinked half-edge");
        let w = &mut self.he[t][1];
        *w = (*w & !INDEX) | e;
    }

    /// Counter-clockwise rotation around the origin of `e`: the next half-edge out of the
    /// same vertex.
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn rot_ccw(&self, e: u32) -> u32 {
        self.twin(prev(e))
    }

    /// Appends a triangle `a, b, c` with unlinked half-edges; returns its first half-edge.
    pub fn add(&mut self, a: u32, b: u32, c: u32) -> Option<u32> {
        let t = self.triangles as usize;
        if 3 * t + 3 > self.he.len() {
            return None;
        }
        self.triangles += 1;
        let e = 3 * t as u32;
        for (i, v) in [a, b, c].into_iter().enumerate() {
            self.he[3 * t + i][0] = v;
            self.he[3 * t + i][1] = NONE;
        }
        Some(e)
    }

    /// Rewrites triangle `t` as `a, b, c` with unlinked, flag-free half-edges.
    pub fn reset(&mut self, t: u32, a: u32, b: u32, c: u32) -> u32 {
        let e = 3 * t;
        for (i, v) in [a, b, c].into_iter().enumerate() {
            self.he[(e + i as u32) as usize][0] = v;
            self.he[(e + i as u32) as usize][1] = NONE;
        }
        e
    }

    /// Splits the triangle of `e0` at new vertex `p` into three; returns a half-edge out
    /// of `p`. Needs two free triangles.
    ///
    /// ```text
    ///         c                  c
    ///        / \                /|\
    ///       /   \      =>      / p \
    ///      a --- b            a --- b
    /// ```
    #[inline]
    pub fn split_triangle(&mut self, e0: u32, p: u32) -> Option<u32> {
        let e1 = next(e0);
        let e2 = next(e1);
        let (a, b, c) = (self.org(e0), self.org(e1), self.org(e2));
        let w1 = self.he[e1 as usize][1];
        let w2 = self.he[e2 as usize][1];
        let t = self.triangles as usize;
        if 3 * t + 6 > self.he.len() {
            return None;
        }
        self.triangles += 2;
        let (f, g) = (3 * t as u32, 3 * t as u32 + 3);
        // Each word written once, links included; the three new edges carry no flags.
        // f: b->c, f+1: c->p, f+2: p->b; g: c->a, g+1: a->p, g+2: p->c.
        self.he[3 * t..3 * t + 6].copy_from_slice(&[
            [b, w1],
            [c, g + 2],
            [p, e1],
            [c, w2],
            [a, e2],
            [p, f + 1],
        ]);
        self.relink(w1, f);
        self.relink(w2, g);
        // triangle e0: a->b, b->p, p->a
        self.he[e1 as usize] = [b, f + 2];
        self.he[e2 as usize] = [p, g + 1];
        Some(e2)
    }

    /// Splits the edge of `e` (a -> b, triangles `a b c` and `b a d`) at new vertex `p`
    /// lying on it, into four triangles; returns a half-edge out of `p`. Needs two free
    /// triangles. Constraint flags of the split edge are kept on both of its pieces.
    ///
    /// ```text
    ///        c                c
    ///       / \              /|\
    ///      a---b     =>     a-p-b
    ///       \ /              \|/
    ///        d                d
    /// ```
    #[inline]
    pub fn split_edge(&mut self, e: u32, p: u32) -> Option<u32> {
        let f = self.twin(e);
        let fl_e = self.flags(e);
        let fl_f = self.flags(f);
        let (e1, e2) = (next(e), prev(e));
        let (f1, f2) = (next(f), prev(f));
        let (a, b, c) = (self.org(e), self.org(e1), self.org(e2));
        let d = self.org(f2);
        let w_e1 = self.he[e1 as usize][1]; // b->c
        let w_f2 = self.he[f2 as usize][1]; // d->b
                                            // t(e): a->p, p->c, c->a     new g: p->b, b->c, c->p
                                            // t(f): b->a ... becomes p->a, a->d, d->p   new h: b->p, p->d, d->b
        let g = self.add(p, b, c)?;
        let h = self.add(b, p, d)?;
        self.put(g + 1, b, w_e1);
        self.put(h + 2, d, w_f2);
        self.he[e1 as usize][0] = p;
        self.he[e1 as usize][1] = NONE;
        // e stays a->p (keep flags), e2 stays c->a
        self.he[f as usize][0] = p; // p->a
        self.he[f2 as usize][0] = d; // d->p
        self.he[f2 as usize][1] = NONE;
        // f1 stays a->d
        self.he[g as usize][1] = fl_e | NONE;
        self.he[h as usize][1] = fl_f | NONE;
        self.link(e, f);
        self.link(g, h);
        self.link(e1, g + 2); // p->c with c->p
        self.link(f2, h + 1); // d->p with p->d
        let _ = (a, f1);
        Some(e1)
    }

    /// Replaces the triangles in slots `cavity` by the star of new vertex `p` over `ring`:
    /// the cavity's boundary half-edges counter-clockwise around `p`, each as its origin and
    /// its twin word (the outside half-edge, with the edge's flags), `ring.len() ==
    /// cavity.len() + 2`. The star's triangles take the cavity's slots, then two free ones;
    /// its `i`-th triangle is `ring[i].0, ring[i + 1].0, p`, with the boundary edge first.
    /// Returns the half-edge `p -> ring[0].0`, or `None` (nothing changed) without two free
    /// slots.
    pub fn star(&mut self, p: u32, cavity: &[u32], ring: &[(u32, u32)]) -> Option<u32> {
        let n = ring.len();
        let t = self.triangles as usize;
        if n != cavity.len() + 2 || 3 * t + 6 > self.he.len() {
            return None;
        }
        self.triangles += 2;
        let slot = |i: usize| match cavity.get(i) {
            Some(&s) => 3 * s,
            None => 3 * (t + i - cavity.len()) as u32,
        };
        for i in 0..n {
            let (s, after, before) = (slot(i), slot((i + 1) % n), slot((i + n - 1) % n));
            let (u, word) = ring[i];
            let (v, _) = ring[(i + 1) % n];
            self.he[s as usize] = [u, word];
            self.relink(word, s);
            self.he[s as usize + 1] = [v, after + 2];
            self.he[s as usize + 2] = [p, before + 1];
        }
        Some(slot(0) + 2)
    }

    /// Flips the edge of `e`: triangles `a b c` (e = a -> b) and `b a d` become
    /// `c d b` and `d c a`. Afterwards `e` is `c -> d` and its twin `d -> c`. The edge must
    /// not be a constraint; the caller checks the quadrilateral is convex.
    ///
    /// ```text
    ///        c                c
    ///       / \              /|\
    ///      a---b     =>     a | b
    ///       \ /              \|/
    ///        d                d
    /// ```
    #[cfg_attr(not(feature = "compact"), inline(always))]
    pub fn flip(&mut self, e: u32) {
        let f = self.twin(e);
        let (n1, n2) = (next(e), prev(e));
        let (m1, m2) = (next(f), prev(f));
        let (a, b, c) = (self.org(e), self.org(n1), self.org(n2));
        let d = self.org(m2);
        let w_n1 = self.he[n1 as usize][1]; // b->c
        let w_n2 = self.he[n2 as usize][1]; // c->a
        let w_m1 = self.he[m1 as usize][1]; // a->d
        let w_m2 = self.he[m2 as usize][1]; // d->b
        self.he[e as usize][0] = c;
        self.he[f as usize][0] = d;
        self.put(n1, d, w_m2);
        self.put(n2, b, w_n1);
        self.put(m1, c, w_n2);
        self.put(m2, a, w_m1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::{vec, vec::Vec};

    fn check_links(m: &Mesh) {
        for e in 0..3 * m.triangles {
            let t = m.twin(e);
            assert_ne!(t, NONE, "half-edge {e} unlinked");
            assert_eq!(m.twin(t), e);
            assert_eq!(m.org(t), m.dst(e), "half-edge {e}");
        }
    }

    /// A closed mesh: triangle 0 1 2 and its three ghosts.
    fn base(he: &mut [[u32; 2]]) -> Mesh<'_> {
        let mut m = Mesh::new(he);
        let e = m.add(0, 1, 2).unwrap();
        let g0 = m.add(1, 0, GHOST).unwrap();
        let g1 = m.add(2, 1, GHOST).unwrap();
        let g2 = m.add(0, 2, GHOST).unwrap();
        m.link(e, g0);
        m.link(e + 1, g1);
        m.link(e + 2, g2);
        m.link(g0 + 1, g2 + 2);
        m.link(g1 + 1, g0 + 2);
        m.link(g2 + 1, g1 + 2);
        m
    }

    /// The star over a cavity of two triangles (0 1 2 split at 3, then 3's triangles
    /// 0 1 3 and 1 2 3 taken out) is linked like a split: four triangles around 4.
    #[test]
    fn a_star_replaces_its_cavity() {
        let mut he = [[0u32; 2]; 60];
        let mut m = base(&mut he);
        let p = m.split_triangle(0, 3).unwrap(); // 3 -> 0 in triangle 0 1 3
        check_links(&m);
        let (a, b) = (tri(p), tri(m.rot_ccw(p)));
        // The cavity {a, b}: boundary counter-clockwise around the new vertex 4.
        let mut ring = Vec::new();
        for t in [a, b] {
            for e in 3 * t..3 * t + 3 {
                let out = tri(m.twin(e));
                if out != a && out != b {
                    ring.push(e);
                }
            }
        }
        assert_eq!(ring.len(), 4);
        // Ordered: each starts where the previous ends.
        let mut order = vec![ring.remove(0)];
        while !ring.is_empty() {
            let end = m.dst(*order.last().unwrap());
            let i = ring.iter().position(|&e| m.org(e) == end).unwrap();
            order.push(ring.remove(i));
        }
        let words: Vec<(u32, u32)> = order.iter().map(|&e| (m.org(e), m.word(e))).collect();
        let before = m.triangles;
        let h = m.star(4, &[a, b], &words).unwrap();
        assert_eq!(m.triangles, before + 2);
        check_links(&m);
        assert_eq!((m.org(h), m.dst(h)), (4, words[0].0));
        let mut deg = 0;
        let mut g = h;
        loop {
            deg += 1;
            g = m.rot_ccw(g);
            if g == h {
                break;
            }
        }
        assert_eq!(deg, 4);
        // Too short a ring: nothing changes.
        assert_eq!(m.star(5, &[a], &words[..2]), None);
        check_links(&m);
    }

    #[test]
    fn split_flip_keep_links() {
        let mut he = [[0u32; 2]; 60];
        let mut m = base(&mut he);
        check_links(&m);
        let p = m.split_triangle(0, 3).unwrap();
        check_links(&m);
        assert_eq!(m.org(p), 3);
        let mut deg = 0;
        let mut h = p;
        loop {
            deg += 1;
            h = m.rot_ccw(h);
            assert_eq!(m.org(h), 3);
            if h == p {
                break;
            }
        }
        assert_eq!(deg, 3);
        let q = m.split_edge(p, 4).unwrap();
        check_links(&m);
        assert_eq!(m.org(q), 4);
        m.constrain(q);
        let e = next(q);
        m.flip(e);
        check_links(&m);
        // The constraint edge moved slots in the flip but kept its flags on both halves.
        let flagged = (0..3 * m.triangles).filter(|&h| m.is_constraint(h)).count();
        assert_eq!(flagged, 2);
    }
}
