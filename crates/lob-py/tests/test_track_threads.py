"""A `lobcore.Track` shared between threads (issue 21, item 13): every call holds the
track's lock, so threads hammering one track never fail ('Already borrowed') and the track
ends as if the calls had been made one after another."""

from __future__ import annotations

import math
import threading

import numpy as np

import lobcore


def lobs(n: int, offset: float) -> tuple[np.ndarray, np.ndarray]:
    """n sensors on a 2 km ring (angles shifted by `offset`), bearings toward (0, 0)."""
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False) + offset
    p = np.c_[2000.0 * np.cos(a), 2000.0 * np.sin(a)]
    return p, np.degrees(np.arctan2(-p[:, 1], -p[:, 0]))


def test_threads_hammering_one_track_never_fail() -> None:
    t = lobcore.Track(policy="drop")
    workers, per_worker = 6, 40
    errors: list[BaseException] = []
    start = threading.Barrier(workers + 2)

    def writer(k: int) -> None:
        p, b = lobs(per_worker, 0.01 * k)
        start.wait()
        try:
            for i in range(per_worker):
                if i % 2:
                    t.add(p[i, 0], p[i, 1], b[i], 5.0)
                else:
                    t.extend(p[i : i + 1], b[i : i + 1], 5.0)
        except BaseException as exc:  # noqa: BLE001 - the test collects every failure
            errors.append(exc)

    def reader() -> None:
        start.wait()
        try:
            for _ in range(300):
                _ = (t.region, t.estimate, t.semi_major, t.history, len(t), repr(t), t.bounded)
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    def copier() -> None:
        start.wait()
        try:
            for _ in range(50):
                c = t.copy()
                assert len(c) <= workers * per_worker
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    threads = [threading.Thread(target=writer, args=(k,)) for k in range(workers)]
    threads += [threading.Thread(target=reader), threading.Thread(target=copier)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert errors == []
    assert t.submitted == workers * per_worker
    # Every LOB went in whole: the ids are the sequence numbers, each exactly once.
    ids = t.history["id"]
    assert sorted(ids.tolist()) == list(range(len(ids)))
    assert t.bounded and t.estimate is not None and np.hypot(*t.estimate) < 50.0
