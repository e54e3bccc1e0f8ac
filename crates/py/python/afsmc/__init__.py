"""The afsmc Rust co-simulation master and study runner from Python.

``simulate(...)`` runs a closed loop in the project's Rust master (the one of
``afsmc simulate``) and returns numpy arrays; ``Study`` is the study runner
of ``afsmc sweep`` (the same Rust code); ``python -m afsmc.sweep`` runs a
study on a Dask cluster. ``Tuner`` is the gain search of ``afsmc tune``;
``python -m afsmc.tune`` runs its loop runs on a Dask cluster.
"""

from ._native import Study, Tuner
from ._native import simulate as _simulate

__all__ = ["Study", "Tuner", "simulate"]


def _text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)  # shortest round-trip digits
    return str(v)


def simulate(system=None, *, plant=None, controller=None, torque=False, params=None,
             start=None, stop=None, step=1e-3, order="gauss-seidel", record=None):
    """Runs ``system`` (an .ssp) or ``plant`` + ``controller`` (.fmu) in the
    Rust master and returns ``{"time": array, "<instance>.<variable>": array}``.

    ``params`` maps ``"instance.variable"`` to a value, as ``afsmc simulate -p``.
    """
    items = None
    if params is not None:
        items = [(k, _text(v)) for k, v in dict(params).items()]
    return _simulate(
        None if system is None else str(system),
        plant=None if plant is None else str(plant),
        controller=None if controller is None else str(controller),
        torque=torque, params=items, start=start, stop=stop, step=step,
        order=order, record=record,
    )
