"""Drawing a film's frames: in batches, in this process, and in worker processes when the drawing
is what the output waits for.  Workers receive the loaded scene by pickle (the file is read once,
by the caller) and hand their batches back in order through shared memory (RGBA, or yuv420p
planes); the batches are the same wherever they are drawn, so the output is the same for any
number of workers.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np

from .encode import LOOKAHEAD, to_yuv420p

_SCENE = None
_EVALUATED: tuple = (None, None)  # this process's last evaluation window: its key and its frames


def _init(scene, scale, motion_blur=1, yuv=False):
    global _SCENE, _EVALUATED
    _SCENE = (scene, scale, motion_blur, yuv)
    _EVALUATED = (None, None)


def _render(task):
    """A batch's frames (RGBA, or yuv420p planes).  ``task`` is (window, a, b): the times of the
    batch's evaluation window and the batch's place in it.  A window's tracks are evaluated once for
    all its batches by each process that draws one of them, over the same times wherever that is:
    numpy's results may differ in the last bit with the length of the arrays, and a frame must be
    the same whichever process draws it."""
    from ..render.raster import draw_evaluated, evaluate_frames

    global _EVALUATED
    scene, scale, motion_blur, yuv = _SCENE
    window, a, b = task
    key = (id(scene), motion_blur, window)
    if _EVALUATED[0] != key:
        _EVALUATED = (key, evaluate_frames(scene, window, motion_blur))
    frames = (draw_evaluated(scene, sub, scale) for sub in _EVALUATED[1][a:b])
    return [to_yuv420p(f) for f in frames] if yuv else list(frames)


_BATCH = 6  # frames per task: what a worker draws and hands back at once
# frames whose tracks are evaluated together, five batches: evaluating 30 frames costs little more
# than 6 (numpy's cost is mostly per call), 0.6 ms a frame for the falling leaves instead of 2.3
_WINDOW = 30


def _tasks(times, first: int = 0, film=None) -> list[tuple]:
    """``times`` as tasks (window, a, b) for :func:`_render`: batches end at film frames that are
    multiples of _BATCH and windows at multiples of _WINDOW (``first``: the film's frame number of
    times[0]), so that a part of a film is cut as the whole film is.  ``film``: the whole film's frame
    times, of which ``times`` are frames first, first + 1, ...; then every window is the film's,
    evaluated whole even where the part begins or ends inside it, and each frame is the very frame
    a render of the whole film draws (else a window is clipped to the part)."""
    n = len(times)
    if film is not None and [float(t) for t in film[first : first + n]] != [float(t) for t in times]:
        raise ValueError("the times are not the film's frames first, first + 1, ...")
    cuts = [0] + list(range(-first % _BATCH or _BATCH, n, _BATCH)) + [n]
    tasks, start, stop, window = [], 0, 0, ()
    for a, b in zip(cuts, cuts[1:]):
        if b <= a:
            continue
        if a >= stop:  # the batch opens a new window (_WINDOW is a multiple of _BATCH)
            lo = (first + a) // _WINDOW * _WINDOW  # film frames lo .. hi - 1
            if film is not None:
                hi = min(len(film), lo + _WINDOW)
                window = tuple(float(t) for t in film[lo:hi])
            else:
                lo, hi = max(lo, first), min(first + n, lo + _WINDOW)
                window = tuple(float(t) for t in times[lo - first : hi - first])
            start, stop = lo - first, hi - first  # where the window lies in ``times`` (it may start before)
        tasks.append((window, a - start, b - start))
    return tasks


def _consecutive(indices) -> bool:
    """Whether ``indices`` are the frames a, a + 1, ..., b - 1 (a part of a film, not the scattered
    frames a resume still needs): then they are drawn as the whole film draws them (``film``)."""
    return len(indices) > 0 and list(indices) == list(range(indices[0], indices[0] + len(indices)))


def film_frames(
    scene, indices, workers: int, scale: float, motion_blur: int = 1, yuv: bool = False, video: bool = False
):
    """The film's frames ``indices``, in order, through :func:`_frames`: frames a, a + 1, ... are
    drawn as the whole film draws them; ``video``: for an encoder, whose look-ahead is not counted
    when choosing workers.  One definition for a render and for a cluster's chunk."""
    film = scene.frame_times()
    return _frames(
        scene,
        [float(film[i]) for i in indices],
        workers,
        scale,
        motion_blur,
        yuv,
        first=indices[0] if len(indices) else 0,
        settle=LOOKAHEAD if video else 0,
        film=film if _consecutive(indices) else None,
    )


_PRELOAD = ["inbetweener.render.raster", "inbetweener.outputs.pool", "inbetweener.scene", "av", "skia"]


def _context():
    import multiprocessing as mp

    # forkserver, not fork: forking a process that runs threads (BLAS, a browser driver) can deadlock;
    # the server is a fresh single-threaded process that imports the renderer once, then forks workers
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(_PRELOAD)
    _temp_dir()
    return ctx


MP_PREFIX = "inbetweener-mp-"  # the fork server's folder, named with the owner's pid like the shared memory


def _temp_dir() -> None:
    """Give multiprocessing a folder for the fork server's socket named with this process's pid, so
    that a later run removes what a SIGKILL left (its own are random ``pymp-XXXX``, left for good)."""
    import atexit
    import shutil
    import tempfile
    from multiprocessing import process

    config = process.current_process()._config  # where multiprocessing.util.get_temp_dir looks first
    if config.get("tempdir") is None:
        config["tempdir"] = tempfile.mkdtemp(prefix=f"{MP_PREFIX}{os.getpid()}-")
        atexit.register(shutil.rmtree, config["tempdir"], True)


def warm_up() -> None:
    """Start the fork server (which imports skia, PyAV and the renderer, ~0.5 s) in the background, so
    that it is ready when the scene is: a command calls this before it reads or generates the scene."""
    import threading
    from multiprocessing import forkserver

    _context()
    threading.Thread(target=forkserver.ensure_running, daemon=True).start()


def _frames(
    scene,
    times,
    workers: int,
    scale: float,
    motion_blur: int = 1,
    yuv: bool = False,
    first: int = 0,
    settle: int = 0,
    film=None,
):
    """Frames in order (RGBA, or yuv420p planes), drawn in this process, and by up to ``workers``
    processes when one is not enough; theirs come back through shared memory, not by pickle.
    ``first``: the film's frame number of ``times[0]``; batches end at the same frames as a render
    of the whole film's, and with ``film`` (the film's frame times) the frames are its (see
    :func:`_tasks`).  ``settle``: frames the consumer takes faster than it will (an encoder's
    look-ahead), not counted when choosing."""
    batches = _tasks(times, first, film)
    initargs = (scene, scale, motion_blur, yuv)
    # this process draws, and the worker processes are started only when the drawing is clearly what
    # the consumer waits for: an encoder that is slower than one drawing thread (libx264 on two cores)
    # gains nothing from them but their start and their share of the cores.  While they start
    # (~0.2 s: the scene unpickled, the drawing warmed up) this process goes on drawing.
    _init(*initargs)
    balance = _Balance(-(-settle // _BATCH))
    starting = None
    k = 0
    try:
        while k < len(batches) and not (starting is not None and starting.ready()):
            t0 = time.perf_counter()
            frames = _render(batches[k])
            t1 = time.perf_counter()
            yield from frames
            k += 1
            if (
                workers > 1
                and starting is None
                and balance.drawing_is_slower(t1 - t0, time.perf_counter() - t1)
                and balance.worth_it(len(batches) - k)
            ):
                starting = _Starting(workers, initargs)
        if starting is None:
            return
        pool = starting.pool()
    except BaseException:
        if starting is not None:
            starting.discard()
        raise
    with pool:
        if k < len(batches):
            from ..render.raster import frame_size

            w, h = frame_size(scene, scale)
            frame_bytes = (w // 2 * 2) * (h // 2 * 2) * 3 // 2 if yuv else w * h * 4  # to_yuv420p crops to even sizes
            yield from _through_shared_memory(pool, batches[k:], 2 * workers, frame_bytes)


class _Balance:
    """Whether the drawing is the bottleneck, from the last few batches drawn here: the time spent
    drawing them against the time their consumer kept this thread waiting (an encoder behind, or a
    full queue).  The first batch (caches being filled) is not counted, nor the first ``settle``."""

    WINDOW = 4
    WAIT_SHARE = 0.1  # the consumer waited less than this share of the drawing time: more drawing helps
    # seconds of drawing left, at the pace of the last batches, below which workers do not pay off:
    # their start (~0.2 s) and the copy of each frame back; a 180-frame film drawn at 4 ms a frame
    # (0.7 s) gained nothing from two (0.96 of this thread alone)
    WORTH = 1.0

    def __init__(self, settle: int = 0):
        from collections import deque

        self.seen, self.settle = 0, max(1, settle)
        self.draw: deque = deque(maxlen=self.WINDOW)
        self.wait: deque = deque(maxlen=self.WINDOW)

    def drawing_is_slower(self, drawing: float, waiting: float) -> bool:
        self.seen += 1
        if self.seen <= self.settle:
            return False
        self.draw.append(drawing)
        self.wait.append(waiting)
        return len(self.draw) == self.WINDOW and sum(self.wait) < self.WAIT_SHARE * sum(self.draw)

    def worth_it(self, left: int) -> bool:
        """Whether ``left`` more batches, at the pace of the last few, are enough drawing to start workers for."""
        return bool(self.draw) and left * sum(self.draw) / len(self.draw) >= self.WORTH


class _Starting:
    """Worker processes being started by a background thread."""

    def __init__(self, count: int, initargs: tuple):
        import pickle
        import threading

        self._pool = self._error = None
        # pickled here, between two batches drawn by this thread: drawing fills caches inside the
        # scene, and a pickle taken meanwhile by the starting thread saw them change
        setup = pickle.dumps(initargs, pickle.HIGHEST_PROTOCOL)
        self._thread = threading.Thread(target=self._start, args=(count, setup), daemon=True)
        self._thread.start()

    def _start(self, count, setup) -> None:
        try:
            self._pool = _Workers(count, setup)
        except BaseException as e:  # noqa: BLE001 - raised again by pool()
            self._error = e

    def ready(self) -> bool:
        return not self._thread.is_alive()

    def pool(self) -> _Workers:
        """The started workers (waiting for them), or the error that stopped their start."""
        self._thread.join()
        if self._error is not None:
            raise self._error
        return self._pool

    def discard(self) -> None:
        """The frames are no longer wanted: stop the workers once they are up."""
        self._thread.join()
        if self._pool is not None:
            self._pool.stop(now=True)


class _Workers:
    """Worker processes fed batches over pipes, each drawing its batches in the order sent.

    Not multiprocessing.Pool: its queues are guarded by named POSIX semaphores, which a SIGKILL
    leaves in /dev/shm for good (random names, nothing to reclaim them by).  Pipes leave nothing;
    a worker that dies is reported, where a Pool would wait for it forever."""

    def __init__(self, count: int, setup: bytes):
        """``setup``: the pickled arguments of :func:`_init`, sent to each worker once all have started
        (not as their arguments: a start waits while the new process reads them), so that they
        unpickle the scene side by side."""
        ctx = _context()
        self.procs, self.conns, self.load = [], [], []
        try:
            for _ in range(count):
                mine, theirs = ctx.Pipe()
                proc = ctx.Process(target=_serve, args=(theirs,), daemon=True)
                proc.start()
                theirs.close()
                self.procs.append(proc)
                self.conns.append(mine)
                self.load.append(0)
            for w in range(count):
                try:
                    self.conns[w].send_bytes(setup)
                except OSError:
                    self._lost(w)
        except BaseException:
            self.stop(now=True)
            raise

    def send(self, task) -> int:
        """Give ``task`` to the least busy worker; returns which, to ask for its result."""
        w = self.load.index(min(self.load))
        try:
            self.conns[w].send(task)
        except OSError:  # it is gone (a broken pipe), which is no fault of the output file
            self._lost(w)
        self.load[w] += 1
        return w

    def _lost(self, w: int):
        from ..errors import InputError

        self.procs[w].join(1)
        raise InputError(
            f"a render worker stopped (exit code {self.procs[w].exitcode}): it was killed, "
            "or the machine ran out of memory",
            "workers",
        )

    def result(self, w: int):
        """The result of the oldest task sent to worker ``w`` (its error raised here)."""
        try:
            status, value = self.conns[w].recv()
        except (EOFError, OSError):
            self._lost(w)
        self.load[w] -= 1
        if status == "error":
            raise value
        return value

    def stop(self, now: bool = False) -> None:
        for conn in self.conns:
            try:
                if not now:
                    conn.send(None)
                conn.close()
            except OSError:
                pass
        for proc in self.procs:
            if now:
                proc.terminate()
            proc.join(5)
            if proc.is_alive():
                proc.kill()
                proc.join()

    def __enter__(self):
        return self

    def __exit__(self, kind, *_):
        self.stop(now=kind is not None)  # an error, or the frames no longer wanted: no waiting for the rest


def _serve(conn) -> None:
    """A worker's life: set up once (the first message), then draw each batch it is sent until told
    to stop (None)."""
    # the parent gone, or no longer listening (it stops its workers when one dies): this worker ends
    # quietly, not with a traceback on the user's terminal
    gone = (EOFError, OSError)
    try:
        _init(*conn.recv())
    except gone:
        return
    while True:
        try:
            task = conn.recv()
        except gone:
            return
        if task is None:
            return
        try:
            answer = ("ok", _render_into(task))
        except Exception as e:  # noqa: BLE001 - raised again in the parent
            answer = ("error", e)
        try:
            conn.send(answer)
        except gone:
            return
        except Exception:  # an error that does not pickle (nothing was sent): its text
            try:
                conn.send(("error", RuntimeError(repr(answer[1]))))
            except gone:
                return


_ATTACHED: dict = {}  # a worker's handles on the shared-memory slots, by name


def _render_into(task) -> list:
    """A worker's task: a batch of frames written into a shared-memory slot (the frames are not
    pickled); returns their shapes."""
    from multiprocessing import shared_memory

    batch, name = task
    frames = _render(batch)
    if name not in _ATTACHED:
        _ATTACHED[name] = shared_memory.SharedMemory(name=name)
    buf = _ATTACHED[name].buf
    offset = 0
    for f in frames:
        np.ndarray((f.size,), np.uint8, buffer=buf, offset=offset)[:] = f.ravel()
        offset += f.size
    return [f.shape for f in frames]


SHM_PREFIX = "inbetweener-"  # shared-memory names carry the owner's pid, so that a later run can reclaim them


def reclaim_leftovers() -> int:
    """Remove the shared-memory blocks (in /dev/shm) and fork-server folders (in the temp folder) of
    renders that were killed: a SIGKILL leaves both.  Returns how many."""
    import shutil
    import tempfile

    from ..fileio import pid_alive

    gone = 0
    shm = Path("/dev/shm")
    for prefix, folder in ((SHM_PREFIX, shm), (MP_PREFIX, Path(tempfile.gettempdir()))):
        for left in folder.glob(f"{prefix}*") if folder.is_dir() else []:
            pid = left.name[len(prefix) :].split("-", 1)[0]
            if pid.isdigit() and not pid_alive(int(pid)):
                if left.is_dir():
                    shutil.rmtree(left, ignore_errors=True)
                else:
                    left.unlink(missing_ok=True)
                gone += 1
    return gone


_LIVE: set = set()  # this process's shared-memory blocks, released however the render ends


def release_shared_memory(blocks=None) -> None:
    """Close and unlink ``blocks`` (default: every block this process still holds)."""
    for block in list(_LIVE if blocks is None else blocks):
        _LIVE.discard(block)
        try:
            block.close()
            block.unlink()
        except (FileNotFoundError, BufferError):
            pass


def _through_shared_memory(pool, batches, slots: int, frame_bytes: int):
    """The frames of ``batches`` in order, each batch rendered by the pool into one of ``slots``
    shared-memory blocks; a block is handed out again once its frames have been copied out."""
    from collections import deque
    from multiprocessing import shared_memory

    reclaim_leftovers()
    blocks = [
        shared_memory.SharedMemory(
            create=True, size=frame_bytes * _BATCH, name=f"{SHM_PREFIX}{os.getpid()}-{k}-{os.urandom(3).hex()}"
        )
        for k in range(min(slots, len(batches)))
    ]
    _LIVE.update(blocks)
    try:
        pending: deque = deque()
        free = deque(range(len(blocks)))
        todo = iter(batches)
        while True:
            while free and (batch := next(todo, None)) is not None:
                k = free.popleft()
                pending.append((k, pool.send((batch, blocks[k].name))))
            if not pending:
                return
            k, worker = pending.popleft()
            frames, offset = [], 0
            for shape in pool.result(worker):
                n = int(np.prod(shape))
                frames.append(np.frombuffer(blocks[k].buf, np.uint8, n, offset).reshape(shape).copy())
                offset += n
            free.append(k)
            yield from frames
    finally:
        release_shared_memory(blocks)


def prefetch(stream, depth: int = 2 * _BATCH):
    """The items of ``stream``, produced by a background thread up to ``depth`` ahead: drawing (skia)
    and encoding (libx264) both release the GIL, so the two overlap even in one process.  Frames are
    drawn a batch at a time: two batches of room let the encoder take one while the next is drawn
    (4 frames of room left it waiting at each batch: 2-12% slower).  If the
    consumer stops early (an error while encoding), the producer stops too and closes ``stream``
    (which shuts its worker pool down)."""
    import queue
    import threading

    q: queue.Queue = queue.Queue(depth)
    done, stop = object(), threading.Event()

    def offer(item) -> bool:
        while not stop.is_set():
            try:
                q.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def produce():
        try:
            for item in stream:
                if not offer(item):
                    break
            else:
                offer(done)
        except BaseException as e:  # handed to the consumer, raised there
            offer(e)
        finally:
            stream.close()

    producer = threading.Thread(target=produce, daemon=True)
    producer.start()
    try:
        while (item := q.get()) is not done:
            if isinstance(item, BaseException):
                raise item
            yield item
    finally:
        stop.set()
        # a producer waiting on workers that died (a signal to the whole process group) never returns:
        # wait for it briefly, then let the process end (the thread is a daemon; the caller releases memory)
        producer.join(timeout=2)
