"""Rendering on a Dask cluster: the chunk tasks of :mod:`inbetweener.outputs.chunked` (one scene's
film) or one task per scene (``render-many``), submitted to a Dask scheduler under keys derived
from the plan, gathered as they end.

Faults are Dask's to survive: a task whose worker dies runs again elsewhere (up to the scheduler's
``distributed.scheduler.allowed-failures``, default 3; then it is a poison chunk and the render
stops, naming its frames); a result held by a dead worker is recomputed.  Needs the optional
extra ``inbetweener[distributed]``.
"""

from __future__ import annotations

import os
import pickle
import threading
import time
import zlib

from ..errors import InputError
from ..lru import LRU

TOPIC = "inbetweener-progress"
WAIT_FOR_WORKERS = 60.0  # seconds to wait for a first worker to join


def _dask():
    try:
        import distributed
    except ImportError:
        raise InputError(
            "rendering on a cluster needs Dask: pip install 'inbetweener[distributed]'", "scheduler"
        ) from None
    return distributed


class Cluster:
    """A client of a running scheduler (``tcp://HOST:PORT``), or of a local cluster of N worker
    processes (``local:N``) bound to 127.0.0.1.  Use as a context manager."""

    def __init__(self, scheduler: str):
        distributed = _dask()
        self.address, self.local = scheduler, None
        try:
            if scheduler.startswith("local:"):
                import warnings

                import dask

                n = _workers(scheduler)
                # one thread per worker process: the renderer and the encoder use a core each anyway; one
                # task at a time on each (saturation 1): a worker that dies is not blamed for a queued chunk
                with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}), warnings.catch_warnings():
                    # its HTTP server (health checks; no dashboard) takes another port when 8787 is taken
                    warnings.filterwarnings("ignore", "Port 8787 is already in use")
                    self.local = distributed.LocalCluster(
                        n_workers=n,
                        threads_per_worker=1,
                        processes=True,
                        host="127.0.0.1",
                        dashboard_address=None,
                        silence_logs=40,
                    )
                self.client = distributed.Client(self.local)
            else:
                self.client = distributed.Client(scheduler, timeout=15)
            self.client.wait_for_workers(1, timeout=WAIT_FOR_WORKERS)
        except (OSError, TimeoutError) as e:
            self.close()
            raise InputError(
                f"cannot reach the scheduler at {scheduler!r} or it has no workers: {e}", "scheduler"
            ) from None
        try:
            self._check_versions()
        except InputError:
            self.close()
            raise

    def _check_versions(self):
        from .plan import version_difference, versions

        mine = versions()
        for worker, theirs in self.client.run(versions).items():  # a module-level function: run by reference
            differs = version_difference(mine, theirs)
            if differs:
                raise InputError(
                    f"the worker {worker} has {differs}: install the same versions on every worker", "scheduler"
                )

    def close(self):
        for thing in (getattr(self, "client", None), self.local):
            if thing is not None:
                try:
                    thing.close()
                except Exception:  # a scheduler that is already gone
                    pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def run(self, scene, tasks, bar):
        """The runner of :func:`~inbetweener.outputs.chunked.render_chunked`: one Dask task per chunk,
        each carrying the scene (:func:`shipped`), so that chunks depend on nothing: the scheduler
        hands them to idle workers one by one, and a worker's death concerns only the chunk it ran."""
        if not tasks:
            return
        plan = tasks[0].plan
        client = self.client
        watch = _Watch(bar, {t.start: t.stop - t.start for t in tasks}, plan.id)
        client.subscribe_topic(TOPIC, watch.event)
        payload = shipped(scene)
        futures = {client.submit(_chunk, payload, t, key=plan.key(t.start), retries=1, pure=False): t for t in tasks}
        try:
            yield from self._gather(futures, watch)
        finally:
            client.unsubscribe_topic(TOPIC)
            client.cancel(list(futures))

    def run_many(self, jobs):
        """One task per scene: ``jobs`` are (scene, output, settings); yields (output, result)."""
        client = self.client
        from .many import render_one

        futures = {
            client.submit(
                render_one, *job, key=f"inbetweener-scene-{k}-{os.urandom(4).hex()}", retries=1, pure=False
            ): _Named(job[1])
            for k, job in enumerate(jobs)
        }
        try:
            yield from self._gather(futures, None)
        finally:
            client.cancel(list(futures))

    def _gather(self, futures: dict, watch):
        distributed = _dask()
        from concurrent.futures import CancelledError

        for future in distributed.as_completed(list(futures)):
            task = futures[future]
            try:
                result = future.result()
            except distributed.KilledWorker:
                # Dask also fails the chunks that were queued on the dying workers: the poison is the one
                # that was started most often
                label = watch.suspect() if watch is not None else None
                raise InputError(
                    f"{label or task.label} killed every worker that ran it (Dask's allowed-failures): "
                    "the render stopped and wrote no file",
                    "scheduler",
                ) from None
            except (CancelledError, OSError, TimeoutError) as e:
                raise InputError(
                    f"lost the scheduler at {self.address!r} ({type(e).__name__}); the finished chunks are "
                    "kept: run the same command with --resume to render only the missing ones",
                    "scheduler",
                ) from None
            if watch is not None:
                watch.finished(task.start)
            future.release()
            yield result


class _Named:
    def __init__(self, output):
        self.start, self.label = output, str(output)


def _workers(scheduler: str) -> int:
    text = scheduler.split(":", 1)[1]
    if not text.isdigit() or int(text) < 1:
        raise InputError(f"expected local:N with N ≥ 1 worker processes, got {scheduler!r}", "scheduler")
    return int(text)


class _Watch:
    """The progress bar of a cluster render: frames done across the workers, from the events the
    tasks send, and the chunk each worker is on."""

    def __init__(self, bar, sizes: dict, plan_id: str):
        self.bar, self.sizes, self.plan = bar, sizes, plan_id
        self.done = dict.fromkeys(sizes, 0)
        self.on: dict = {}
        self.ended: set = set()  # chunks whose results are in: their late events are ignored
        self.starts = dict.fromkeys(sizes, 0)  # how many times each chunk was started
        self.lock = threading.Lock()

    def event(self, event):
        msg = event[1] if isinstance(event, tuple) else event
        if (
            not isinstance(msg, dict)
            or msg.get("plan") != self.plan
            or msg.get("start") not in self.done
            or msg["start"] in self.ended
        ):
            return
        with self.lock:
            if msg["done"] == 0:
                self.starts[msg["start"]] += 1
            self.done[msg["start"]] = msg["done"]
            self.on[msg["worker"]] = msg["start"]
            self._show()

    def suspect(self) -> str | None:
        """The chunk started most often (at least twice) without ending."""
        time.sleep(0.5)  # the last start events may still be on their way
        with self.lock:
            counts = {s: n for s, n in self.starts.items() if s not in self.ended and n >= 2}
        if not counts:
            return None
        start = max(counts, key=counts.get)
        return f"frames {start}:{start + self.sizes[start]}"

    def finished(self, start):
        with self.lock:
            self.ended.add(start)
            self.done[start] = self.sizes[start]
            self.on = {w: s for w, s in self.on.items() if s != start}
            self._show()

    def _show(self):
        if self.bar is None:
            return
        note = "  ".join(f"{w.rsplit(':', 1)[-1]}: {s}:{s + self.sizes[s]}" for w, s in sorted(self.on.items()))
        self.bar.update(sum(self.done.values()), note)


def shipped(scene) -> tuple:
    """The scene as a task carries it: its document (compressed; a compiled scene is ~15x larger) and
    the folder its assets are in, compiled again by each worker once; a scene built in code, which has
    no document, by pickle."""
    from pathlib import Path

    from ..scene.io import dumps

    if scene.model is None:
        return "pickle", zlib.compress(pickle.dumps(scene))
    return "document", zlib.compress(dumps(scene).encode()), str(Path(scene.base).resolve())


_SCENES = LRU(4)  # a worker's compiled scenes, by their shipped form's digest


def _unship(payload):
    import hashlib
    import json

    key = hashlib.sha256(payload[1] + "".join(payload[2:]).encode()).hexdigest()
    scene = _SCENES.get(key)
    if scene is None:
        if payload[0] == "pickle":
            scene = pickle.loads(zlib.decompress(payload[1]))
        else:
            from ..scene import load_scene

            scene = load_scene(json.loads(zlib.decompress(payload[1])), base=payload[2])
        _SCENES.put(key, scene)
    return scene


def _chunk(payload, task):
    """A worker's task: one chunk drawn in this worker process (one process per core: no pool)."""
    from distributed import get_worker

    from .chunked import run_task

    try:
        scene = _unship(payload)
    except InputError as e:  # a missing asset, seen by this worker
        import socket

        return task.start, InputError(f"{task.label} on {socket.gethostname()}: {e.message}", e.path, e.file)

    worker = get_worker()
    state = {"done": 0, "sent": time.monotonic()}

    def send():
        worker.log_event(
            TOPIC, {"plan": task.plan.id, "start": task.start, "done": state["done"], "worker": worker.address}
        )

    def step():
        state["done"] += 1
        now = time.monotonic()
        if now - state["sent"] > 0.25:
            state["sent"] = now
            send()

    send()  # started
    return run_task(scene, task, 1, step)
