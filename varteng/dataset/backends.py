"""Who renders the shards: this process, local worker processes, or Ray.

Every backend hands out whole shards (:func:`varteng.dataset.shards.render_shard`) to workers
that each open one EGL context when they start and keep it until they stop. A worker that dies
(killed, crashed) is replaced and its shard given out again, up to :data:`MAX_ATTEMPTS` times; a
shard that fails with an error is not retried (the same spec fails the same way) and ends the
run. Since a frame depends on the spec, its seed and its index only, the output is the same
whichever backend and however many workers rendered it.

- :func:`run_inline`: this process (``workers=1``), the reference.
- :func:`run_processes`: ``workers`` processes started with ``multiprocessing``'s *spawn*
  method (a fresh interpreter each: no GL state or threads inherited through fork). Each worker
  reports on a pipe of its own: a worker killed while it writes can then break only its own
  pipe, never the lock of a queue the others share (a SIGKILL taken while holding a shared
  ``multiprocessing.Queue``'s write lock left every other worker blocked on it for ever).
- :func:`run_ray`: one Ray actor per worker (``pip install 'varteng[ray]'``), on a running
  cluster (``address``) or a local one; ``gpus_per_worker`` > 0 reserves GPUs for each actor and
  opens the EGL device Ray assigns it (untested here: this machine has no GPU).
"""

from __future__ import annotations

import shutil
import traceback
from collections import deque
from collections.abc import Callable
from pathlib import Path

from ..errors import VartengError
from .shards import render_shard, render_shards
from .spec import Spec

MAX_ATTEMPTS = 3
OWN_THREAD_CORES = 2  # a worker with up to this many cores rasterises in its own thread (share_cores)
Progress = Callable[[int], None]


def _noop(n: int) -> None:
    pass


def run_inline(spec: Spec, out: Path, shards: list[int], progress: Progress = _noop, library=None) -> None:
    """Render ``shards`` of ``spec`` into ``out`` in this process (llvmpipe sized by
    :func:`share_cores` as for one worker, where this process has not opened EGL before: Mesa
    reads ``LP_NUM_THREADS`` once a process)."""
    from .frames import FrameRenderer

    share_cores(1)
    r = FrameRenderer(spec, library=library)
    try:
        render_shards(spec, shards, out, r, on_frame=lambda: progress(1))
    finally:
        r.release()


# -- local processes ------------------------------------------------------------------------------
def usable_cores() -> list[int]:
    """The cores this process may run on (its CPU affinity: ``taskset``, a container's cpuset),
    in order; every core where the platform cannot tell."""
    import os

    try:
        return sorted(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not Linux
        return list(range(os.cpu_count() or 1))


def share_cores(workers: int) -> None:
    """Before a worker's EGL context exists: let llvmpipe (Mesa's CPU rasteriser) use this
    worker's share of the cores this process may use (:func:`usable_cores`: a worker started
    under ``taskset -c 0`` has one), so N workers do not run N × cores rendering threads (a
    user's own ``LP_NUM_THREADS`` wins). A share of up to :data:`OWN_THREAD_CORES` cores is 0
    threads: llvmpipe then rasterises in the worker's drawing thread, with the interpreter's
    lock released (``glFlush`` through ctypes), while the worker's other threads pose the next
    frames and encode the last ones' files on the other core
    (:meth:`~varteng.dataset.frames.FrameRenderer.frames`); a hand-over to rasteriser threads
    costs CPU (one worker on 2 cores, 0 against 2 threads, 360 frames a run in separate
    processes, interleaved, 2026-12-15 at load 2.9-3.3: 16.3-22.5 against 16.9-23.1 ms of CPU
    a frame, lower in 7 of 7 pairs, frames/s higher in 5 of 7: 92.4 / 95.1 against 73.2 /
    73.2 frames/s in the two rounds the machine gave it most). 2 workers on 2 cores: ~1 ms less
    CPU a frame than 1 thread each (five runs side by side at load 3-6, in 4 of the 5). The
    pixels are the same with any number of threads. A larger share keeps its cores as threads
    (not measured here: 2 cores).

    Workers are not pinned to cores: two workers each pinned to a core of its own against the
    same two unpinned, four interleaved pairs at load 2.4-2.8 (2026-12-15), were 0.78-1.10× as
    fast (slower in 3 of 4); on a machine shared with other work a pinned worker cannot leave a
    busy core."""
    import os

    share = len(usable_cores()) // max(1, workers)
    os.environ.setdefault("LP_NUM_THREADS", str(share if share > OWN_THREAD_CORES else 0))


def _worker_main(wid: int, spec: Spec, out: str, device: int | None, tasks, results, workers: int = 1) -> None:
    """A worker process: one FrameRenderer (one EGL context) for its life, shards from ``tasks``
    until a None arrives; every frame and every finished shard sent on ``results`` (the write end
    of this worker's own pipe)."""
    from .frames import FrameRenderer

    share_cores(workers)
    try:
        r = FrameRenderer(spec, device)
    except Exception as e:  # noqa: BLE001 - reported to the coordinator, which ends the run
        results.send(("error", wid, None, str(e)))
        return
    while True:
        k = tasks.get()
        if k is None:
            break
        try:
            n = render_shard(spec, k, Path(out), r, on_frame=lambda k=k: results.send(("frame", wid, k, 1)))
            results.send(("done", wid, k, n))
        except VartengError as e:
            results.send(("error", wid, k, str(e)))
        except Exception:  # noqa: BLE001
            results.send(("error", wid, k, traceback.format_exc()))
    r.release()


class _Pool:
    """Worker processes, each with its own task queue (so the coordinator knows which shard a
    dead worker held) and its own result pipe (``procs[wid]`` = (process, tasks, read end)).
    Each worker has a slot 0..n-1, its EGL device on GPU machines; a replacement takes the dead
    worker's (not a device beyond the n first)."""

    def __init__(self, spec: Spec, out: Path, n: int, gpus_per_worker: float):
        import multiprocessing as mp

        self.mp = mp.get_context("spawn")
        self.spec, self.out, self.gpus = spec, str(out), gpus_per_worker
        self.n = n
        self.procs: dict[int, tuple] = {}
        self.slots: dict[int, int] = {}
        self.started = 0
        for _ in range(n):
            self.start()

    def start(self) -> int:
        wid = self.started
        self.started += 1
        taken = {self.slots[w] for w in self.procs}
        slot = min(set(range(self.n)) - taken)
        self.slots[wid] = slot
        device = slot if self.gpus > 0 else None
        tasks = self.mp.Queue()
        reader, writer = self.mp.Pipe(duplex=False)
        p = self.mp.Process(target=_worker_main,
                            args=(wid, self.spec, self.out, device, tasks, writer, self.n),
                            name=f"varteng-dataset-{wid}", daemon=True)
        p.start()
        writer.close()  # the worker's copy is the only one: its death reads as the pipe's end
        self.procs[wid] = (p, tasks, reader)
        return wid

    def messages(self, timeout: float) -> list[tuple]:
        """What the workers sent, waiting up to ``timeout`` s for the first message. A pipe that
        ended or broke (its worker died, maybe mid-message) is closed and left to
        :func:`_replace_dead`."""
        from multiprocessing.connection import wait

        open_ = {r: wid for wid, (_, _, r) in self.procs.items() if not r.closed}
        got = []
        for r in wait(list(open_), timeout=timeout):
            try:
                while r.poll():
                    got.append(r.recv())
            except Exception:  # noqa: BLE001 - the end, or a message cut off by its writer's death
                r.close()
        return got

    def pids(self) -> list[int]:
        return [p.pid for p, _, _ in self.procs.values() if p.pid is not None]

    def stop(self, wait: bool) -> None:
        for p, tasks, _ in self.procs.values():
            if p.is_alive():
                if wait:
                    tasks.put(None)
                else:
                    p.terminate()
        for p, _, reader in self.procs.values():
            p.join(timeout=10 if wait else 2)
            if p.is_alive():
                p.kill()
                p.join(timeout=2)
            reader.close()
        self.procs.clear()


def run_processes(spec: Spec, out: Path, shards: list[int], workers: int, progress: Progress = _noop,
                  gpus_per_worker: float = 0.0, on_start: Callable[[list[int]], None] | None = None) -> None:
    """Render ``shards`` with ``workers`` local processes (see the module doc). ``on_start``
    receives the workers' process ids once they are started."""
    pool = _Pool(spec, out, workers, gpus_per_worker)
    if on_start is not None:
        on_start(pool.pids())
    pending: deque[int] = deque(shards)
    busy: dict[int, int] = {}
    partial: dict[int, int] = {}
    attempts: dict[int, int] = {}
    ok = False
    try:
        while pending or busy:
            for wid in list(pool.procs):
                if wid not in busy and pending:
                    k = pending.popleft()
                    busy[wid] = k
                    pool.procs[wid][1].put(k)
            for kind, wid, k, value in pool.messages(timeout=0.2):
                if kind == "frame":
                    partial[k] = partial.get(k, 0) + 1
                    progress(1)
                elif kind == "done":
                    busy.pop(wid, None)
                    partial.pop(k, None)
                elif kind == "error":
                    where = f"shard {k}: " if k is not None else ""
                    raise VartengError(f"dataset worker failed: {where}{value}")
            _replace_dead(pool, busy, pending, partial, attempts, progress)
        ok = True
    finally:
        pool.stop(wait=ok)


def _replace_dead(pool: _Pool, busy: dict, pending: deque, partial: dict, attempts: dict, progress: Progress) -> None:
    for wid, (p, _, reader) in list(pool.procs.items()):
        if p.is_alive():
            continue
        p.join(timeout=1)
        reader.close()
        del pool.procs[wid]
        for tmp in Path(pool.out).glob(f".shard-*.tmp-{p.pid}-*"):  # what it left part-way
            shutil.rmtree(tmp, ignore_errors=True)
        k = busy.pop(wid, None)
        if k is not None:
            attempts[k] = attempts.get(k, 0) + 1
            if attempts[k] >= MAX_ATTEMPTS:
                raise VartengError(f"shard {k}: its worker died {attempts[k]} times (exit code {p.exitcode}); "
                                   "giving up")
            progress(-partial.pop(k, 0))
            pending.appendleft(k)
        pool.start()


# -- Ray ----------------------------------------------------------------------------------------
class ShardWorker:
    """The body of a Ray actor: one FrameRenderer (one EGL context) for the actor's life."""

    def __init__(self, spec: Spec, out: str, gpus: float, workers_per_node: int = 1):
        from .frames import FrameRenderer

        share_cores(workers_per_node)
        device = None
        if gpus > 0:
            import ray

            ids = ray.get_gpu_ids()
            device = int(ids[0]) if ids else None
        self.spec, self.out = spec, Path(out)
        self.renderer = FrameRenderer(spec, device)

    def render(self, k: int) -> int:
        return render_shard(self.spec, k, self.out, self.renderer)

    def pid(self) -> int:
        import os

        return os.getpid()


def connect_ray(address: str | None):
    """The ``ray`` module, connected: to Ray already initialised in this process, to ``address``
    (``auto``: a cluster started with ``ray start`` if there is one, else a new local one)."""
    try:
        import ray
    except ImportError:
        raise VartengError("--ray needs Ray: pip install 'varteng[ray]'") from None
    if ray.is_initialized():
        return ray
    if address in (None, "", "auto"):
        try:
            ray.init(address="auto", log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError):
            ray.init(log_to_driver=False)
    else:
        try:
            ray.init(address=address, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as e:
            raise VartengError(f"cannot connect to the Ray cluster at {address} ({e})") from None
    return ray


def run_ray(spec: Spec, out: Path, shards: list[int], workers: int, address: str | None = "auto",
            progress: Progress = _noop, gpus_per_worker: float = 0.0) -> None:
    """Render ``shards`` with ``workers`` Ray actors (see the module doc). ``out`` must be on a
    file system every node of the cluster sees."""
    ray = connect_ray(address)
    from ray.exceptions import RayActorError, RayTaskError

    Actor = ray.remote(num_cpus=1, num_gpus=gpus_per_worker, max_restarts=0)(ShardWorker)

    def spawn():
        return Actor.remote(spec, str(Path(out).resolve()), gpus_per_worker, workers)

    actors = [spawn() for _ in range(workers)]
    pids = ray.get([a.pid.remote() for a in actors])
    pending: deque[int] = deque(shards)
    running: dict = {}  # future -> (actor index, shard)
    attempts: dict[int, int] = {}
    try:
        while pending or running:
            idle = [i for i in range(len(actors)) if i not in {a for a, _ in running.values()}]
            for i in idle:
                if not pending:
                    break
                k = pending.popleft()
                running[actors[i].render.remote(k)] = (i, k)
            done, _ = ray.wait(list(running), num_returns=1, timeout=1.0)
            for f in done:
                i, k = running.pop(f)
                try:
                    progress(ray.get(f))
                    if not (Path(out) / f"shard-{k:05d}").is_dir():
                        raise VartengError(f"shard {k}: the Ray worker finished but the shard is not in {out} "
                                           "(is the output folder shared with every node?)")
                except RayActorError:
                    attempts[k] = attempts.get(k, 0) + 1
                    if attempts[k] >= MAX_ATTEMPTS:
                        raise VartengError(f"shard {k}: its Ray worker died {attempts[k]} times; giving up") from None
                    for tmp in Path(out).glob(f".shard-*.tmp-{pids[i]}-*"):  # what it left part-way
                        shutil.rmtree(tmp, ignore_errors=True)
                    actors[i] = spawn()
                    pids[i] = ray.get(actors[i].pid.remote())
                    pending.appendleft(k)
                except RayTaskError as e:
                    cause = getattr(e, "cause", None)
                    raise VartengError(f"dataset worker failed: shard {k}: {cause or e}") from None
    finally:  # the actors go; the cluster stays the caller's
        for a in actors:
            ray.kill(a)
