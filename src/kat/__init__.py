"""kat: keepaway transfer — rebuilds, runs and audits the neuro-evolution behaviour-transfer study."""

from kat._numba_cache import configure_numba_cache, install_index_lock

__version__ = "0.1.0"

configure_numba_cache()
install_index_lock()
