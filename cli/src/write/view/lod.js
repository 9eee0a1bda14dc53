// The islets 3-D view's level of detail: a coarse version of a big mesh, drawn while the
// view moves. Vertex clustering on an xy grid: every vertex goes to its grid cell (land
// and water vertices in separate clusters), each cluster is represented by its vertex
// nearest to the cluster's mean xy, and a triangle is kept when its three vertices fall
// in three different clusters, once (a second triangle on the same three clusters is
// dropped). The coarse triangles index the full mesh's own vertices, so the vertex
// buffers, the colours and the shading are shared. Vertices on rings and breaklines, and
// water vertices, keep clusters of their own while they are few, so the lines stay on
// the coarse surface and the shores do not move.
"use strict";
const isletsLod = (function () {
  // Larger than any grid index: cells are at least 1/2^24 of the extent.
  const MAX_CELLS_PER_AXIS = 1 << 24;

  // The smallest power of two at least n (and at least 16).
  function pow2(n) {
    let p = 16;
    while (p < n) p *= 2;
    return p;
  }

  function hash2(a, b) {
    let h = Math.imul(a, 0x9e3779b1) ^ Math.imul(b + 0x7f4a7c15, 0x85ebca77);
    h ^= h >>> 15;
    h = Math.imul(h, 0x2c1b3c6d);
    return h ^ (h >>> 12);
  }

  function hash3(a, b, c) {
    return hash2(hash2(a, b), c);
  }

  // Which vertices keep a cluster of their own: those on segments and the water ones,
  // or those on segments only, or none, whichever first stays within `budget`.
  function pins(nVertices, nLand, segments, budget) {
    const pinned = new Uint8Array(nVertices);
    let onLines = 0;
    for (let i = 0; i < segments.length; i++) {
      if (!pinned[segments[i]]) {
        pinned[segments[i]] = 1;
        onLines++;
      }
    }
    let water = 0;
    for (let v = nLand; v < nVertices; v++) if (!pinned[v]) water++;
    if (onLines + water <= budget) {
      pinned.fill(1, nLand);
      return { pinned, count: onLines + water };
    }
    if (onLines <= budget) return { pinned, count: onLines };
    pinned.fill(0);
    return { pinned, count: 0 };
  }

  // The grid cells of the unpinned vertices, as an open-addressing table from cell
  // (ix, iy * 2 + water) to cluster number.
  function Cells(nVertices) {
    const size = pow2(2 * nVertices);
    this.mask = size - 1;
    this.kx = new Int32Array(size);
    this.ky = new Int32Array(size);
    this.id = new Int32Array(size);
    this.bytes = 12 * size;
  }
  Cells.prototype.clear = function () {
    this.id.fill(-1);
  };
  // The cluster of cell (x, y); `next` when the cell is new.
  Cells.prototype.find = function (x, y, next) {
    let i = hash2(x, y) & this.mask;
    for (;;) {
      const id = this.id[i];
      if (id < 0) {
        this.kx[i] = x;
        this.ky[i] = y;
        this.id[i] = next;
        return next;
      }
      if (this.kx[i] === x && this.ky[i] === y) return id;
      i = (i + 1) & this.mask;
    }
  };

  // Numbers the clusters for cell size `s`: cluster[v] for every vertex; returns their count.
  function clusterAll(g, s, cluster) {
    const { positions, nLand, pinned, cells, x0, y0 } = g;
    const nVertices = cluster.length;
    cells.clear();
    let next = 0;
    for (let v = 0; v < nVertices; v++) {
      if (pinned[v]) {
        cluster[v] = next++;
        continue;
      }
      const ix = Math.floor((positions[3 * v] - x0) / s);
      const iy = Math.floor((positions[3 * v + 1] - y0) / s) * 2 + (v >= nLand ? 1 : 0);
      const c = cells.find(ix, iy, next);
      if (c === next) next++;
      cluster[v] = c;
    }
    return next;
  }

  // The area of the mesh in xy.
  function area(positions, triangles) {
    let sum = 0;
    for (let t = 0; t < triangles.length; t += 3) {
      const a = 3 * triangles[t], b = 3 * triangles[t + 1], c = 3 * triangles[t + 2];
      const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1];
      const vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1];
      sum += Math.abs(ux * vy - uy * vx);
    }
    return sum / 2;
  }

  // Replaces each vertex's cluster number by the cluster's representative: the vertex
  // nearest to the mean xy of the cluster's vertices.
  function representatives(positions, cluster, nClusters) {
    const sx = new Float64Array(nClusters);
    const sy = new Float64Array(nClusters);
    const n = new Uint32Array(nClusters);
    for (let v = 0; v < cluster.length; v++) {
      const c = cluster[v];
      sx[c] += positions[3 * v];
      sy[c] += positions[3 * v + 1];
      n[c]++;
    }
    const best = new Float64Array(nClusters).fill(Infinity);
    const rep = new Int32Array(nClusters);
    for (let v = 0; v < cluster.length; v++) {
      const c = cluster[v];
      const dx = positions[3 * v] - sx[c] / n[c], dy = positions[3 * v + 1] - sy[c] / n[c];
      const d = dx * dx + dy * dy;
      if (d < best[c]) {
        best[c] = d;
        rep[c] = v;
      }
    }
    for (let v = 0; v < cluster.length; v++) cluster[v] = rep[cluster[v]];
    return 36 * nClusters;
  }

  // The triangles on three different representatives, each set of three once; each
  // starts at its smallest vertex and keeps its orientation.
  function collapse(triangles, rep) {
    let candidates = 0;
    for (let t = 0; t < triangles.length; t += 3) {
      const a = rep[triangles[t]], b = rep[triangles[t + 1]], c = rep[triangles[t + 2]];
      if (a !== b && b !== c && a !== c) candidates++;
    }
    const out = new Uint32Array(3 * candidates);
    const size = pow2(2 * candidates);
    const mask = size - 1;
    const seen = new Int32Array(size).fill(-1);
    let m = 0;
    for (let t = 0; t < triangles.length; t += 3) {
      let a = rep[triangles[t]], b = rep[triangles[t + 1]], c = rep[triangles[t + 2]];
      if (a === b || b === c || a === c) continue;
      // Rotate so that a is the smallest.
      if (b < a && b < c) {
        const k = a;
        a = b;
        b = c;
        c = k;
      } else if (c < a && c < b) {
        const k = c;
        c = b;
        b = a;
        a = k;
      }
      const lo = b < c ? b : c, hi = b < c ? c : b;
      let i = hash3(a, lo, hi) & mask;
      for (;;) {
        const j = seen[i];
        if (j < 0) {
          seen[i] = m;
          out[3 * m] = a;
          out[3 * m + 1] = b;
          out[3 * m + 2] = c;
          m++;
          break;
        }
        const q = out[3 * j + 1], r = out[3 * j + 2];
        if (out[3 * j] === a && ((q === b && r === c) || (q === c && r === b))) break;
        i = (i + 1) & mask;
      }
    }
    return { triangles: out.subarray(0, 3 * m), bytes: out.byteLength + seen.byteLength };
  }

  // The coarse mesh of (positions, triangles) with about `target` triangles: its
  // triangles (uint32, the full mesh's vertex numbers) and what it took.
  // `nLand`: the first water vertex; `segments`: the rings' and breaklines' vertices;
  // `min`, `max`: the bounding box.
  function coarseMesh(positions, triangles, nLand, segments, min, max, target) {
    const t0 = performance.now();
    const nVertices = positions.length / 3;
    // A mesh of C vertices spread over a region has about 2C triangles.
    const clusters = Math.max(1, Math.round(target / 2));
    const { pinned, count: nPinned } = pins(nVertices, nLand, segments, clusters / 3);
    const free = clusters - nPinned;
    const cells = new Cells(nVertices);
    const cluster = new Int32Array(nVertices);
    const extent = Math.max(max[0] - min[0], max[1] - min[1]) || 1;
    const g = { positions, nLand, pinned, cells, x0: min[0], y0: min[1] };
    // The cell size: first as if the vertices were spread evenly over the mesh's area,
    // then corrected by the number of clusters it gave (fewer with larger cells).
    const smallest = extent / (MAX_CELLS_PER_AXIS / 2);
    let s = Math.min(Math.max(Math.sqrt(area(positions, triangles) / free), smallest), extent);
    let nClusters = 0;
    let trials = 0;
    while (trials < 6) {
      nClusters = clusterAll(g, s, cluster);
      trials++;
      const ratio = (nClusters - nPinned) / free;
      if (ratio > 0.88 && ratio < 1.12) break;
      const next = Math.min(Math.max(s * Math.sqrt(ratio), smallest), extent);
      if (next === s) break;
      s = next;
      if (trials === 6) nClusters = clusterAll(g, s, cluster);
    }
    let bytes = cells.bytes + cluster.byteLength + pinned.byteLength;
    bytes += representatives(positions, cluster, nClusters);
    const out = collapse(triangles, cluster);
    bytes += out.bytes;
    return {
      triangles: out.triangles,
      cell: s,
      clusters: nClusters,
      pinned: nPinned,
      trials,
      scratchBytes: bytes,
      ms: performance.now() - t0,
    };
  }

  return { coarseMesh };
})();
