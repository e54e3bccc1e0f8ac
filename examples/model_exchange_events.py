"""What ArmPlant's event indicators change for fmpy's CVODE (docs/fmi.md,
"Model Exchange"): the recorded voltage staircase of
tests/python/test_model_exchange.py (3 s, a new command every 10 ms,
saturating now and then), with the smooth (tanh) and the saturated
(clamp) friction, CVODE at rtol 1e-6 and 1e-8 with the FMU's 12 event
indicators and with fmpy told there are none, each against CVODE at rtol
1e-10 with them. Prints the worst q and I differences.

    .venv/bin/python examples/model_exchange_events.py
"""

import pathlib
import sys

import fmpy
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
import test_model_exchange as t  # noqa: E402


def run(indicators, rtol, friction):
    path = t.fmu_path("2.0")
    md = fmpy.read_model_description(path)
    if not indicators:
        md.numberOfEventIndicators = 0
    start = dict(t.start_values(), friction_model=friction)
    r = fmpy.simulate_fmu(
        path,
        fmi_type="ModelExchange",
        stop_time=t.T_END,
        relative_tolerance=rtol,
        output_interval=t.HOLD,
        input=t.fmpy_input("2.0"),
        start_values=start,
        output=t.OUTPUTS,
        model_description=md,
    )
    return t.columns(r)


def main():
    for friction in (1, 2):
        ref = run(True, 1e-10, friction)
        for rtol in (1e-6, 1e-8):
            for indicators in (True, False):
                d = np.abs(run(indicators, rtol, friction) - ref)
                print(
                    f"friction_model {friction}, rtol {rtol:g}, event indicators "
                    f"{'on ' if indicators else 'off'}: q {d[:, :3].max():.2e} rad, I {d[:, 3:].max():.2e} A"
                )


if __name__ == "__main__":
    main()
