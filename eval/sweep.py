"""Runs specs on a local process pool or on Ray; results come back to the driver, which alone writes the store.

Local: `concurrent.futures.ProcessPoolExecutor` with the spawn start method (a fresh interpreter per
worker: no torch or MuJoCo state forked from the driver). With one worker the runs execute in the
driver's process, with a progress bar for each run. Ray (`pip install -e ".[ray]"`): each run is one
Ray task of one CPU; `ray.init(address)` joins a cluster, no address starts a local Ray.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Callable, Iterable

from eval.runner import execute

BACKENDS = ("local", "ray")
ORPHAN_POLL_SECONDS = 1.0


def _exit_with_driver(driver_pid: int) -> None:
    """Pool-worker initializer: end this worker once its driver is gone.

    A driver killed outright (SIGKILL, SIGTERM, a closed terminal) cannot tell its workers to stop, and
    they would run their hour-long runs to the end for nobody. When the parent dies the worker is
    re-parented, so a daemon thread polls the parent's pid and exits the worker on a change.
    """
    def watch() -> None:
        while os.getppid() == driver_pid:
            time.sleep(ORPHAN_POLL_SECONDS)
        os._exit(1)  # its run is unfinished and unrecorded, so a rerun of the sweep redoes it

    threading.Thread(target=watch, name="exit-with-driver", daemon=True).start()


def run_local(specs: list[dict], workers: int, on_result: Callable[[dict, dict], None], run_bar=None,
              job: Callable[..., dict] = execute) -> None:
    """Runs `job(spec)` for every spec (`eval.runner.execute` unless told otherwise; it must be picklable)."""
    if workers == 1:
        for spec in specs:
            bar = run_bar(spec) if run_bar else None
            record = job(spec, progress=bar.update) if bar else job(spec)
            if bar:
                bar.close()
            on_result(spec, record)
        return
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_exit_with_driver,
                             initargs=(os.getpid(),)) as pool:
        pending = {pool.submit(job, spec): spec for spec in specs}
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    on_result(pending.pop(future), future.result())
        except BaseException:  # Ctrl-C or a failed run: drop what has not started, then re-raise
            for future in pending:
                future.cancel()
            raise


def run_ray(specs: list[dict], address: str | None, on_result: Callable[[dict, dict], None]) -> None:
    try:
        import ray
    except ImportError as error:
        raise SystemExit('--backend ray needs Ray: pip install -c constraints.txt -e ".[ray]"') from error
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=address, include_dashboard=False, log_to_driver=False, configure_logging=False)
    pending = {}
    try:
        remote = ray.remote(num_cpus=1)(execute)
        pending = {remote.remote(spec): spec for spec in specs}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                on_result(pending.pop(ref), ray.get(ref))
    except BaseException:  # Ctrl-C or a failed run: cancel what is still out, then re-raise
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started_here:
            ray.shutdown()


def run(specs: Iterable[dict], backend: str, workers: int, address: str | None,
        on_result: Callable[[dict, dict], None], run_bar=None) -> None:
    specs = list(specs)
    if not specs:
        return
    if backend == "ray":
        run_ray(specs, address, on_result)
    else:
        run_local(specs, workers, on_result, run_bar)
