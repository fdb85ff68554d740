"""What the job server loads before it serves: the jobs' imports, numba's target context and the compiled
kernels numba's cache holds, without calling a kernel (a call could start threads; the server must not
have any when it forks).

Kept apart from kat.serve.server because it imports numba (the server's client must not).
"""

from __future__ import annotations

import importlib
import os
import sys

# what the handed-off jobs import (workflow/scripts/*.py: the runs and baselines; the aggregate, the tables,
# figures, claims and replays, whose pandas, scipy and matplotlib imports cost more than most of their
# jobs) and the modules Snakemake's script preamble unpickles its object with
PRELOAD = ("kat.vocabulary", "kat.audit.provenance", "kat.ne.run", "kat.td.run", "kat.policies", "kat.sim",
           "kat.io", "kat.study.aggregate", "kat.analysis.catalogue", "kat.analysis.figures", "kat.replay",
           "kat.replay.select", "snakemake.iocontainers", "snakemake.logging", "snakemake.io")


def preload() -> int:
    """Import the jobs' modules, set up numba's target context (what a job's first compiled call pays)
    and load the compiled kernels numba's cache holds for them (:func:`load_cached_kernels`), without
    calling a kernel: nothing may start a thread. Returns the number of kernel versions loaded."""
    from kat.sim.compile import ensure_compiled

    ensure_compiled()  # a cold cache: every kernel compiled once, in a child process, before any job forks
    for name in PRELOAD:
        importlib.import_module(name)
    from numba.core.registry import cpu_target

    from kat.code_hash import import_cache

    cpu_target.target_context.refresh()
    import_cache()  # the imported names of each module version, which every job's code hash reads
    return load_cached_kernels()


def load_cached_kernels() -> int:
    """Load, into every compiled function of the imported kat modules, the versions that numba's on-disk
    cache holds for this code and machine (what a job's first call of each would load), compiling
    nothing: only index entries whose code and machine match are loaded. Returns how many."""
    from numba.core.caching import FunctionCache
    from numba.core.dispatcher import Dispatcher

    loaded = 0
    for name, module in list(sys.modules.items()):
        if name != "kat" and not name.startswith("kat."):
            continue
        for obj in list(vars(module).values()):
            cache = getattr(obj, "_cache", None)
            if not isinstance(obj, Dispatcher) or not isinstance(cache, FunctionCache):
                continue
            try:  # numba's cache index: {(signature, machine, code hashes): file}
                cache_file = cache._cache_file
                index = cache_file._load_index()
                codegen = obj.targetctx.codegen()
                for key, data_name in index.items():
                    sig = key[0]
                    # numba writes the index before the data file: a name without its file is another
                    # process's compile in progress, which compile() here would repeat in full
                    if (key == cache._index_key(sig, codegen) and sig not in obj.overloads
                            and os.path.exists(os.path.join(cache_file._cache_path, data_name))):
                        obj.compile(sig)
                        loaded += 1
            except Exception:  # an unreadable index: the job loads (or compiles) the kernel itself
                continue
    return loaded
