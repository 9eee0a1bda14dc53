"""The triangulation releases the GIL: checked by what another thread can do during
the call, never by timing (house rule). And the Delaunay phase on several threads
(``threads=``, issue #14): the same triangles, and the threads that ran reported."""

import sys
import threading
import time

import numpy as np
import pytest

import islets
from islets import _native


def test_another_thread_runs_python_during_the_call(rng):
    pts = rng.uniform(0, 1, size=(300_000, 2))
    empty = np.zeros(0, dtype=np.uint32)
    seeds = np.zeros((0, 2))
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1
            # Gives the GIL back voluntarily: with the huge switch interval below,
            # sleeping is the only way the GIL moves between the two threads, so the
            # counter can advance during the call only if the call released the GIL.
            time.sleep(1e-4)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    t = threading.Thread(target=count)
    try:
        t.start()
        while counter[0] == 0:
            time.sleep(1e-3)
        before = counter[0]
        options = dict(domain="nesting", keep_islets=False, fill="even-odd", crossings="resolve")
        tri, _, _, summary, _ = _native.triangulate(
            pts, np.zeros(0), (empty, empty), (empty, empty), seeds, options
        )
        during = counter[0] - before
    finally:
        stop.set()
        t.join()
        sys.setswitchinterval(old)
    assert summary["triangles"] == tri.shape[0] > 0
    assert during > 0, "the counter did not move: the GIL was held during the call"


def test_threads_at_once_give_the_same_meshes(rng):
    inputs = [rng.uniform(0, 1, size=(50_000, 2)) for _ in range(4)]
    serial = [islets.triangulate(p).triangles for p in inputs]
    results = [None] * len(inputs)

    def work(i):
        results[i] = islets.triangulate(inputs[i]).triangles

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(inputs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, results):
        np.testing.assert_array_equal(a, b)


def canonical(mesh):
    """The triangles as a set of rows (each rotated to start at its smallest vertex)
    with their region and depth, sorted: the order of the output is not compared."""
    t = mesh.triangles
    k = t.argmin(axis=1)
    rows = np.arange(len(t))
    rot = np.stack([t[rows, k], t[rows, (k + 1) % 3], t[rows, (k + 2) % 3]], axis=1)
    full = np.column_stack([rot, mesh.regions, mesh.depths]).astype(np.int64)
    return full[np.lexsort(full.T[::-1])]


def test_the_delaunay_phase_on_two_threads_gives_the_same_triangles(rng):
    """islets.triangulate(..., threads=): the same set of triangles (regions, depths)
    for 1 and 2 threads on 100 000 random points with a land ring and a kept lake, in
    another order; summary["threads"] says how many ran."""
    n = 100_000
    pts = rng.uniform(0, 1000, size=(n, 2))
    ang = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    lake = np.column_stack([500.3 + 200 * np.cos(ang), 499.7 + 200 * np.sin(ang)])
    land = np.array([[-1, -1], [1001, -1], [1001, 1001], [-1, 1001]], dtype=np.float64)
    pts = np.vstack([pts, land, lake])
    rings = [list(range(n, n + 4)), list(range(n + 4, n + 44))]
    one = islets.triangulate(pts, rings=rings, keep_islets=True, threads=1)
    two = islets.triangulate(pts, rings=rings, keep_islets=True, threads=2)
    assert one.summary["threads"] == 1
    assert two.summary["threads"] == 2
    assert len(one) == len(two) > 2 * n - 100
    assert (one.depths == 1).sum() > 1000
    assert not np.array_equal(one.triangles, two.triangles)  # another order ...
    np.testing.assert_array_equal(canonical(one), canonical(two))  # ... the same set
    # 0 (the default): every core the machine reports, at most the 3 strips.
    every = islets.triangulate(pts, rings=rings, keep_islets=True)
    assert 1 <= every.summary["threads"] <= 3
    np.testing.assert_array_equal(canonical(every), canonical(one))
    # Without rings, too.
    free1 = islets.triangulate(pts[:n], threads=1)
    free2 = islets.triangulate(pts[:n], threads=2)
    assert (free1.summary["threads"], free2.summary["threads"]) == (1, 2)
    np.testing.assert_array_equal(canonical(free1), canonical(free2))


def test_small_inputs_and_refinement_run_on_one_thread(rng):
    pts = rng.uniform(0, 1, size=(1000, 2))
    assert islets.triangulate(pts, threads=2).summary["threads"] == 1
    big = rng.uniform(0, 1, size=(70_000, 2))
    refined = islets.triangulate(big, threads=2, quality=20, max_steiner=100)
    assert refined.summary["threads"] == 1
    # At most 64 threads (the core's MAX_THREADS), each a strip of 1024 points or more.
    assert islets.triangulate(big, threads=10**30).summary["threads"] == 64
    from shapely.geometry import Polygon

    square = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    assert islets.from_shapely([square], threads=2).summary["threads"] == 1


@pytest.mark.parametrize("bad", [-1, 1.5, "2", True, None])
def test_a_bad_threads_value_is_an_islets_error(bad):
    with pytest.raises(islets.IsletsError, match="threads") as e:
        islets.triangulate([[0, 0], [1, 0], [0, 1]], threads=bad)
    assert e.value.status == "ISLETS_INVALID_OPTION"
    assert e.value.detail == {"option": "threads"}
