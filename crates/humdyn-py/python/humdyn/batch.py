"""Batches of independent tasks — scenario variants, trials, a grid of body
sizes — run one by one, on a local process pool, or on a Ray cluster, with
the same results.

    import humdyn
    from humdyn import batch

    runs = batch.scenarios("scenarios/vertical-jump.toml",
                           [{"body.human.mass": m} for m in (60.0, 70.0, 80.0)],
                           backend="local")          # or "ray" (ray.init() first), "serial"
    for r in runs:
        print(r.ok, r.task, r.value["com_z"].max() if r.ok else r.error)

``batch.map(function, items)`` runs any picklable function of one item.
Every task's outcome comes back in the order of ``items`` as a ``Done``:
``ok``, ``value`` (the function's result) or ``error`` (the exception's
type and message with the task's input), so that one failed task does not
stop the others. Progress goes to stderr.
"""

import concurrent.futures
import sys
import time
import traceback
from typing import Any, Callable, Iterable, List, Mapping, Optional

__all__ = ["Done", "map", "scenarios"]


class Done:
    """One task's outcome: ``task`` (its input), ``ok``, ``value`` or
    ``error`` (a string naming the exception and the input)."""

    __slots__ = ("task", "ok", "value", "error")

    def __init__(self, task, ok, value=None, error=None):
        self.task, self.ok, self.value, self.error = task, ok, value, error

    def __repr__(self):
        return f"Done(ok={self.ok}, task={self.task!r}" + ("" if self.ok else f", error={self.error!r}") + ")"


def _call(function, item):
    """Runs one task, catching its failure (so that workers report it)."""
    try:
        return Done(item, True, value=function(item))
    except Exception as e:  # a task's failure is its outcome
        detail = traceback.format_exception_only(type(e), e)[-1].strip()
        return Done(item, False, error=f"{detail} (task {item!r})")


class _Progress:
    def __init__(self, total, show):
        self.total, self.done, self.failed, self.show, self.start = total, 0, 0, show, time.monotonic()

    def tick(self, done):
        self.done += 1
        self.failed += not done.ok
        if self.show:
            elapsed = time.monotonic() - self.start
            sys.stderr.write(f"\rbatch: {self.done}/{self.total} done, {self.failed} failed, {elapsed:.1f} s")
            if self.done == self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def map(function: Callable[[Any], Any], items: Iterable[Any], backend: str = "local",
        workers: Optional[int] = None, progress: bool = True) -> List[Done]:
    """Runs ``function(item)`` for every item; returns their ``Done`` in the
    order of ``items``.

    ``backend``: ``"serial"`` (this process), ``"local"`` (a process pool of
    ``workers`` processes, default: the CPU count), or ``"ray"`` (remote
    tasks on the cluster ``ray.init(...)`` connected to; initialised
    locally when it is not). ``function`` and the items must pickle (a
    ``humdyn.Model`` does)."""
    items = list(items)
    bar = _Progress(len(items), progress)
    if backend == "serial":
        out = []
        for item in items:
            out.append(_call(function, item))
            bar.tick(out[-1])
        return out
    if backend == "local":
        out = [None] * len(items)
        with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(_call, function, item): k for k, item in enumerate(items)}
            for f in concurrent.futures.as_completed(futures):
                k = futures[f]
                try:
                    out[k] = f.result()
                except Exception as e:  # the worker itself died
                    out[k] = Done(items[k], False, error=f"{type(e).__name__}: {e} (task {items[k]!r})")
                bar.tick(out[k])
        return out
    if backend == "ray":
        import ray

        if not ray.is_initialized():
            ray.init(num_cpus=workers)
        remote = ray.remote(_call)
        refs = [remote.remote(function, item) for item in items]
        index = {ref: k for k, ref in enumerate(refs)}
        out = [None] * len(items)
        pending = list(refs)
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                k = index[ref]
                try:
                    out[k] = ray.get(ref)
                except Exception as e:  # the task's worker died
                    out[k] = Done(items[k], False, error=f"{type(e).__name__}: {e} (task {items[k]!r})")
                bar.tick(out[k])
        return out
    raise ValueError(f'backend: expected "serial", "local" or "ray", got {backend!r}')


class _Scenario:
    """Runs one variant of a scenario file (picklable, unlike a closure)."""

    def __init__(self, path):
        self.path = str(path)

    def __call__(self, overrides):
        from . import run_scenario

        return run_scenario(self.path, overrides)


def scenarios(path, variants: Iterable[Mapping[str, object]], backend: str = "local",
              workers: Optional[int] = None, progress: bool = True) -> List[Done]:
    """Runs the scenario file ``path`` once per dict of ``variants`` (its
    overrides, see ``humdyn.run_scenario``); each ``Done.value`` is the
    variant's ``Results``."""
    return map(_Scenario(path), variants, backend=backend, workers=workers, progress=progress)
