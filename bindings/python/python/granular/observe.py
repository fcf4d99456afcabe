"""Measurements of a configuration (the Rust library's ``granular::observe``).

Each function takes a ``Simulation`` (measured at its observation time, never
perturbed) or plain arrays: positions of shape (N, 2) with ``box=(Lx, Ly)`` and
``diameters=`` (a float, or an array of shape (N,)), so configurations from other
codes are analysed the same way. Results are read-only numpy arrays or small
objects holding them. Invalid input raises ``ObserveError`` (a ValueError) with
the library's message.
"""

from . import _granular

_native = _granular.observe

__all__ = [name for name in dir(_native) if not name.startswith("_")]
globals().update({name: getattr(_native, name) for name in __all__})
