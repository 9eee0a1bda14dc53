"""The triangulation releases the GIL: checked by what another thread can do during
the call, never by timing (house rule)."""

import sys
import threading
import time

import numpy as np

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
        tri, _, _, summary, _ = _native.triangulate(
            pts, np.zeros(0), empty, empty, empty, empty, seeds, "nesting", False, "even-odd", "resolve"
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
