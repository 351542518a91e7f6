"""Where many independent jobs run: a local process pool, or a running Dask cluster.

Both give the same small interface, used by campaigns and by the batch analysis of bags:
``unordered(fn, items)`` submits ``fn(item)`` for every item and yields ``(position, result)``
as each job finishes (a job that raised yields its exception instead of a result), and
``cancel()`` drops what has not finished (Ctrl-C) and returns the jobs that had finished
but were not yielded yet. ``fn`` must be a module-level function and
the items plain picklable data.

* :class:`LocalPool`: ``workers`` processes started once (forked from this one, so they
  already have the package imported); each runs many jobs, no process start per job.
* :class:`DaskCluster`: a ``distributed.Client`` connected to ``dask scheduler`` at
  ``address``; its ``dask worker`` processes must run the project's environment (the same
  installed g500_onshore and config/).
"""
from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any, Callable, Iterable, Iterator, Protocol

__all__ = ["Executor", "LocalPool", "DaskCluster", "default_workers"]


def default_workers() -> int:
    """The number of CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class Executor(Protocol):
    description: str

    def unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[tuple[int, Any]]: ...

    def cancel(self) -> list[tuple[int, Any]]: ...

    def close(self) -> None: ...


def _ignore_sigint(initializer: Callable[[], None] | None) -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)     # Ctrl-C is the parent's to handle
    if initializer is not None:
        initializer()


class LocalPool:
    """A process pool of ``workers`` processes (``initializer`` runs once in each)."""

    def __init__(self, workers: int, initializer: Callable[[], None] | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.description = f"local pool of {workers} worker{'s' if workers > 1 else ''}"
        ctx = multiprocessing.get_context("fork") if "fork" in multiprocessing.get_all_start_methods() else None
        self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_ignore_sigint,
                                         initargs=(initializer,))
        self._pending: set[Future] = set()
        self._where: dict[Future, int] = {}

    @staticmethod
    def _outcome(f: Future) -> Any:
        exc = f.exception()
        return exc if exc is not None else f.result()

    def unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[tuple[int, Any]]:
        self._where = {}
        for i, item in enumerate(items):
            self._where[self._pool.submit(fn, item)] = i
        self._pending = set(self._where)
        while self._pending:
            done, _ = wait(self._pending, return_when=FIRST_COMPLETED)
            for f in sorted(done, key=self._where.__getitem__):
                self._pending.discard(f)
                yield self._where[f], self._outcome(f)

    def cancel(self) -> list[tuple[int, Any]]:
        finished = sorted((self._where[f], self._outcome(f)) for f in self._pending
                          if f.done() and not f.cancelled())
        for f in self._pending:
            f.cancel()
        self._pending = set()
        # running jobs are stopped with their processes (the pool's own children only)
        procs = list(getattr(self._pool, "_processes", {}).values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            p.join(timeout=5)
        return finished

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> "LocalPool":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class DaskCluster:
    """Jobs on a running Dask cluster (``dask scheduler`` + ``dask worker`` processes);
    ``timeout`` [s] bounds the connection to the scheduler."""

    def __init__(self, address: str, timeout: float = 10.0) -> None:
        from distributed import Client

        try:
            self._client = Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise ConnectionError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        n = len(self._client.scheduler_info(n_workers=-1).get("workers", {}))
        self.description = f"Dask cluster at {address} ({n} worker{'s' if n != 1 else ''})"
        self._futures: list[Any] = []
        self._yielded: set[Any] = set()

    def unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[tuple[int, Any]]:
        from distributed import as_completed

        items = list(items)
        self._futures = self._client.map(fn, items, pure=False)
        self._yielded = set()
        self._where = {f.key: i for i, f in enumerate(self._futures)}
        for f in as_completed(self._futures, loop=self._client.loop):
            exc = f.exception()
            self._yielded.add(f.key)
            yield self._where[f.key], (exc if exc is not None else f.result())

    def cancel(self) -> list[tuple[int, Any]]:
        finished = [(self._where[f.key], f.result()) for f in self._futures
                    if f.key not in self._yielded and f.status == "finished"]
        if self._futures:
            self._client.cancel(self._futures)
        self._futures = []
        return sorted(finished, key=lambda x: x[0])

    def close(self) -> None:
        self._client.close()

    def __enter__(self) -> "DaskCluster":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
