"""The ArmPlant as Model Exchange in fmpy, FMI 2.0 and FMI 3.0: fmpy's own
solver (CVODE, BDF with a dense linear solver) integrates the plant's 12
states.

- Under a recorded voltage command (a staircase held over 10 ms, as a
  sampled-data controller emits it, driving the supply into its limit),
  fmpy `simulate_fmu(..., fmi_type='ModelExchange')` gives the q and I of
  the same FMU run as Co-Simulation at tight integrator settings, and of
  the scipy Radau reference of the same equations
  (tests/python/radau_reference.py, the reference of tests/radau.rs).
- The run crosses the built-in pulses' first slot boundaries, which the FMU
  declares as time events (docs/fmi.md, "Model Exchange").
- CVODE's Jacobian from the FMU's analytic directional derivatives
  (fmi2/fmi3GetDirectionalDerivative) instead of CVODE's difference quotients:
  the same solution, and the solver's step, RHS and Jacobian counts of
  both runs (printed; `pytest -s` shows them).
- The directional derivatives against central differences of the
  derivatives, through the C API.

The FMUs are build/ArmPlant.fmu and build/fmi3/ArmPlant.fmu; run
scripts/package.sh first.
"""

import ctypes
import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMUS = {"2.0": ROOT / "build" / "ArmPlant.fmu", "3.0": ROOT / "build" / "fmi3" / "ArmPlant.fmu"}
VERSIONS = sorted(FMUS)
HERE = pathlib.Path(__file__).resolve().parent

HOLD = 0.01  # s, the command's hold interval
T_END = 3.0  # s: past the first pulse boundaries at 2.5 s
# The Radau reference costs about 0.1 ms per evaluation in Python: it
# covers the first second (100 held commands, five saturating).
RADAU_END = 1.0
# CVODE's relative tolerance; its absolute tolerances follow from the
# FMU's nominals (fmpy: atol = rtol * nominal).
RTOL = 1e-10
# What "equal" means here: the paper's accuracy scale is 1e-6 rad; 1e-8 rad
# is a hundred times tighter and still above what both integrators reach
# at these settings (measured worst about 1e-10 rad, `pytest -s`). The
# currents' scale is a few amperes; 1e-6 A is the same relative accuracy.
Q_BOUND = 1e-8
I_BOUND = 1e-6

STATES = [f"{n}[{i}]" for n in ("q", "qd", "I", "xi") for i in (1, 2, 3)]
DERIVATIVES = [f"der({s})" for s in STATES]


def fmu_path(version="2.0"):
    path = FMUS[version]
    if not path.is_file():
        pytest.fail(f"{path} is missing: package the FMUs first with scripts/package.sh")
    return str(path)


def command_at(k):
    """The k-th held command, V: a deterministic pseudo-random staircase
    that reaches beyond u_max = 40 V now and then (the plant saturates)."""
    rng = np.random.default_rng(1000 + k)
    u = rng.uniform(-12.0, 12.0, 3)
    if k % 37 == 5:
        u[k % 3] = 55.0 if k % 2 else -55.0
    return u


def segments():
    return int(round(T_END / HOLD))


def fmpy_input(version):
    """The staircase as fmpy's input table: each switch time twice, the
    old value then the new one (an input event). FMI 3.0 names the array
    `u`, FMI 2.0 its elements."""
    rows = []
    for k in range(segments()):
        u = command_at(k)
        rows.append((k * HOLD, *u))
        rows.append(((k + 1) * HOLD, *u))
    if version == "3.0":
        dtype = [("time", float), ("u", float, (3,))]
        return np.array([(r[0], r[1:]) for r in rows], dtype=dtype)
    dtype = [("time", float)] + [(f"u[{i}]", float) for i in (1, 2, 3)]
    return np.array(rows, dtype=dtype)


def start_values():
    # The default pulses: their slots begin at 2.5 s, inside the run.
    return {"dist_profile": 1}


OUTPUTS = [f"q[{i}]" for i in (1, 2, 3)] + [f"I[{i}]" for i in (1, 2, 3)]


def outputs(version):
    return OUTPUTS if version == "2.0" else ["q", "I"]


def run_me(version, jacobian=False):
    """simulate_fmu as Model Exchange; returns (result, CVODE counters)."""
    import fmpy
    import fmpy.sundials as sundials

    stats = {}
    original = sundials.CVodeSolver
    solver = analytic_jacobian_solver(original, stats, version) if jacobian else counting_solver(original, stats)
    sundials.CVodeSolver = solver
    try:
        result = fmpy.simulate_fmu(
            fmu_path(version),
            fmi_type="ModelExchange",
            stop_time=T_END,
            relative_tolerance=RTOL,
            output_interval=HOLD,
            input=fmpy_input(version),
            start_values=start_values(),
            output=outputs(version),
        )
    finally:
        sundials.CVodeSolver = original
    return result, stats


def cvode_library():
    from fmpy.sundials.libraries import sundials_cvode

    return sundials_cvode


def read_counters(cvode_mem, stats):
    lib = cvode_library()
    for name, key in [
        ("CVodeGetNumSteps", "steps"),
        ("CVodeGetNumRhsEvals", "rhs"),
        ("CVodeGetNumJacEvals", "jacobians"),
        ("CVodeGetNumLinRhsEvals", "rhs_for_jacobians"),
    ]:
        f = getattr(lib, name)
        f.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_long)]
        f.restype = ctypes.c_int
        n = ctypes.c_long(0)
        assert f(cvode_mem, ctypes.byref(n)) == 0, name
        # CVodeReInit at events restarts the counters: accumulate.
        stats[key] = stats.get(key + "_done", 0) + n.value


def counting_solver(base, stats):
    class Counting(base):
        def step(self, t, t_next):
            out = super().step(t, t_next)
            read_counters(self.cvode_mem, stats)
            return out

        def reset(self, time):
            for k in ("steps", "rhs", "jacobians", "rhs_for_jacobians"):
                stats[k + "_done"] = stats.get(k, 0)
            return super().reset(time)

    return Counting


def analytic_jacobian_solver(base, stats, version):
    """CVODE with its Jacobian from the FMU's directional derivatives:
    column j is the tangent of the derivatives along state j."""
    lib = cvode_library()
    from fmpy.sundials.libraries import sundials_sunmatrixdense

    jac_fn = ctypes.CFUNCTYPE(
        ctypes.c_int,
        ctypes.c_double,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,
    )
    set_jac = lib.CVodeSetJacFn
    set_jac.argtypes = [ctypes.c_void_p, jac_fn]
    set_jac.restype = ctypes.c_int
    data = sundials_sunmatrixdense.SUNDenseMatrix_Data
    data.argtypes = [ctypes.c_void_p]
    data.restype = ctypes.POINTER(ctypes.c_double)
    counting = counting_solver(base, stats)

    class Analytic(counting):
        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            fmu = kwargs["get_dx"].__self__
            column_of = jacobian_columns(fmu, version)
            n = 12

            def jac(t, y, fy, J, user_data, tmp1, tmp2, tmp3):
                # CVODE called the RHS at (t, y) before: the FMU holds them.
                a = data(J)
                for j in range(n):
                    column = column_of(j)
                    if column is None:
                        return -1
                    for i in range(n):
                        a[j * n + i] = column[i]  # column-major
                return 0

            self._jac = jac_fn(jac)  # keep alive
            assert set_jac(self.cvode_mem, self._jac) == 0

    return Analytic


def jacobian_columns(fmu, version):
    """A function j -> the derivatives' tangent along state j (None on a
    failed call), through the version's directional-derivative call."""
    import fmpy

    md = fmpy.read_model_description(fmu_path(version))
    by_name = {v.name: v.valueReference for v in md.modelVariables}
    n = len(STATES)
    column = (ctypes.c_double * n)()
    if version == "2.0":
        unknown = (ctypes.c_uint * n)(*[by_name[d] for d in DERIVATIVES])
        seed = (ctypes.c_double * 1)(1.0)

        def of(j):
            known = (ctypes.c_uint * 1)(by_name[STATES[j]])
            ok = fmu.fmi2GetDirectionalDerivative(fmu.component, unknown, n, known, 1, seed, column) == 0
            return column if ok else None

        return of
    # FMI 3.0: the arrays q, qd, I, xi and der(...); state j is element
    # j % 3 of array j // 3, seeded as that array with a unit vector.
    arrays = ["q", "qd", "I", "xi"]
    unknown = (ctypes.c_uint * 4)(*[by_name[f"der({a})"] for a in arrays])

    def of(j):
        known = (ctypes.c_uint * 1)(by_name[arrays[j // 3]])
        seed = (ctypes.c_double * 3)(*[1.0 if k == j % 3 else 0.0 for k in range(3)])
        ok = fmu.fmi3GetDirectionalDerivative(fmu.component, unknown, 4, known, 1, seed, 3, column, n) == 0
        return column if ok else None

    return of


def run_cs():
    """The same FMU as Co-Simulation at tight settings (DOPRI45, rtol = atol
    = 1e-12), the same command set before each 1 ms step of its hold."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    path = fmu_path()
    md = fmpy.read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = fmpy.extract(path)
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="ArmPlant", instanceName="cs")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.setInteger([vr["integrator"], vr["dist_profile"]], [2, start_values()["dist_profile"]])
    s.setReal([vr["rtol"], vr["atol"]], [1e-12, 1e-12])
    s.enterInitializationMode()
    s.exitInitializationMode()
    out_vrs = [vr[n] for n in OUTPUTS]
    u_vrs = [vr[f"u[{i}]"] for i in (1, 2, 3)]
    steps = int(round(HOLD / 1e-3))
    rows = [s.getReal(out_vrs)]
    t = 0.0
    for k in range(segments()):
        s.setReal(u_vrs, list(command_at(k)))
        for j in range(steps):
            s.doStep(t, 1e-3)
            t = (k * steps + j + 1) * 1e-3
        rows.append(s.getReal(out_vrs))
    s.terminate()
    s.freeInstance()
    return np.array(rows)


def radau_request():
    """The reference's request from the FMU's own start values."""
    import fmpy

    md = fmpy.read_model_description(fmu_path())
    start = {v.name: v.start for v in md.modelVariables}

    def vec(name):
        return [float(start[f"{name}[{i}]"]) for i in (1, 2, 3)]

    u_max = float(start["u_max"])
    return {
        "arm": {
            "links": {
                "d1": float(start["d1"]),
                "a2": float(start["a2"]),
                "a3": float(start["a3"]),
                "m": vec("m"),
                "lc": vec("lc"),
                "ixx": vec("Ixx"),
                "iyy": vec("Iyy"),
                "izz": vec("Izz"),
            },
            "motors": {
                "resistance": vec("R"),
                "inductance": vec("L"),
                "kb": vec("Kb"),
                "km": vec("Km"),
                "jm": vec("Jm"),
                "bm": vec("Bm"),
                "gear": vec("r"),
            },
            "friction": {
                "fv": vec("Fv"),
                "fc": vec("Fc"),
                "model": {1: "Tanh", 2: "Saturated"}[int(start["friction_model"])],
                "v_eps": float(start["v_eps"]),
            },
            "g": float(start["g"]),
            "u_max": u_max,
        },
        "actuation": 1,
        "drive": {"bandwidth": vec("drive_bandwidth"), "resistance": vec("drive_R"), "inductance": vec("drive_L")},
        "profile": start_values()["dist_profile"],
        "dist_peak": [float(start["dist_fraction"]) * u_max] * 3,
        "t0": 0.0,
        "initial": {"q": vec("q0"), "qd": vec("qd0"), "i": vec("I0")},
        "rtol": 1e-11,
        "atol": 1e-12,
        "segments": [
            {"t1": (k + 1) * HOLD, "u": list(command_at(k)), "d": [0.0] * 3}
            for k in range(int(round(RADAU_END / HOLD)))
        ],
    }


def run_radau():
    proc = subprocess.run(
        [sys.executable, str(HERE / "radau_reference.py")],
        input=json.dumps(radau_request()),
        capture_output=True,
        text=True,
        timeout=1200,
        cwd=HERE,
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    return np.hstack([np.array(out["q"]), np.array(out["i"])])


def columns(result):
    """The outputs q and I at the hold grid k * HOLD, as 6 columns. fmpy
    records an input event's time twice (before and after it); the states
    are continuous there, so both rows hold the same q and I and the first
    is kept."""
    t = result["time"]
    grid = np.round(t / HOLD).astype(int)
    on_grid = np.abs(t - grid * HOLD) < 1e-9
    _, first = np.unique(grid[on_grid], return_index=True)
    names = result.dtype.names
    if "q" in names:  # FMI 3.0: two arrays
        rows = np.hstack([result["q"], result["I"]])
    else:
        rows = np.column_stack([result[n] for n in OUTPUTS])
    return rows[on_grid][first]


def worst(a, b):
    """Largest |a - b| over the q columns and over the I columns."""
    d = np.abs(a - b)
    return d[:, :3].max(), d[:, 3:].max()


@pytest.fixture(scope="module", params=VERSIONS)
def runs(request):
    version = request.param
    me, me_stats = run_me(version, jacobian=False)
    me_jac, jac_stats = run_me(version, jacobian=True)
    return {
        "version": version,
        "me": columns(me),
        "me_jac": columns(me_jac),
        "stats": me_stats,
        "jac_stats": jac_stats,
    }


@pytest.fixture(scope="module")
def cs():
    return run_cs()


@pytest.fixture(scope="module")
def radau():
    return run_radau()


def test_model_exchange_equals_co_simulation(runs, cs):
    assert runs["me"].shape == cs.shape == (segments() + 1, 6), (runs["me"].shape, cs.shape)
    dq, di = worst(runs["me"], cs)
    print(
        f"\nFMI {runs['version']} Model Exchange (CVODE rtol {RTOL}) vs Co-Simulation "
        f"(DOPRI45 1e-12): q {dq:.2e} rad, I {di:.2e} A"
    )
    assert dq <= Q_BOUND and di <= I_BOUND, (dq, di)


def test_model_exchange_equals_the_radau_reference(runs, radau):
    me = runs["me"][1 : len(radau) + 1]  # the reference reports the segment ends
    dq, di = worst(me, radau)
    print(
        f"\nFMI {runs['version']} Model Exchange vs scipy Radau (rtol 1e-11, first {RADAU_END} s): "
        f"q {dq:.2e} rad, I {di:.2e} A"
    )
    assert dq <= Q_BOUND and di <= I_BOUND, (dq, di)


def test_analytic_jacobian_gives_the_same_solution_with_fewer_evaluations(runs):
    dq, di = worst(runs["me"], runs["me_jac"])
    s, j = runs["stats"], runs["jac_stats"]
    print(
        f"\nFMI {runs['version']}, CVODE, difference-quotient Jacobian: {s['steps']} steps, {s['rhs']} RHS + "
        f"{s['rhs_for_jacobians']} RHS for {s['jacobians']} Jacobians"
        f"\nFMI {runs['version']}, CVODE, directional derivatives: {j['steps']} steps, {j['rhs']} RHS + "
        f"{j['rhs_for_jacobians']} RHS for {j['jacobians']} Jacobians"
        f"\nsolutions differ by q {dq:.2e} rad, I {di:.2e} A"
    )
    assert dq <= Q_BOUND and di <= I_BOUND, (dq, di)
    # Difference quotients cost one RHS per state per Jacobian; the
    # analytic Jacobian none.
    assert s["jacobians"] > 0 and s["rhs_for_jacobians"] == 12 * s["jacobians"], s
    assert j["jacobians"] > 0 and j["rhs_for_jacobians"] == 0, j


@pytest.mark.parametrize("version", VERSIONS)
def test_directional_derivatives_equal_central_differences(version):
    """Through the directional-derivative call of a Model Exchange instance
    at a state away from rest, every column against central differences of
    the derivatives."""
    import fmpy

    path = fmu_path(version)
    md = fmpy.read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = fmpy.extract(path)
    if version == "2.0":
        from fmpy.fmi2 import FMU2Model

        m = FMU2Model(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="ArmPlant", instanceName="dd")
        m.instantiate()
        m.setupExperiment(startTime=0.0)
        m.enterInitializationMode()
        m.exitInitializationMode()
        m.newDiscreteStates()
        m.enterContinuousTimeMode()
        m.setReal([vr["u[1]"], vr["u[2]"], vr["u[3]"]], [5.0, -3.0, 8.0])
        get_dx = m.getDerivatives
    else:
        from fmpy.fmi3 import FMU3Model

        m = FMU3Model(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="ArmPlant", instanceName="dd")
        m.instantiate()
        m.enterInitializationMode(startTime=0.0)
        m.exitInitializationMode()
        m.updateDiscreteStates()
        m.enterContinuousTimeMode()
        m.setFloat64([vr["u"]], [5.0, -3.0, 8.0])
        get_dx = m.getContinuousStateDerivatives
    m.setTime(0.1)
    column_of = jacobian_columns(m, version)
    x0 = np.array([0.3, -0.7, 1.1, 0.9, -1.3, 0.4, 2.0, -1.0, 0.5, 0.0, 0.0, 0.0])
    n = len(STATES)
    for j in range(n):
        m.setContinuousStates((ctypes.c_double * n)(*x0), n)
        column = column_of(j)
        assert column is not None, STATES[j]
        dd = np.array(column)
        h = 1e-6 * max(1.0, abs(x0[j]))
        plus, minus = x0.copy(), x0.copy()
        plus[j] += h
        minus[j] -= h
        fp, fm = (ctypes.c_double * n)(), (ctypes.c_double * n)()
        m.setContinuousStates((ctypes.c_double * n)(*plus), n)
        assert get_dx(fp, n) == 0
        m.setContinuousStates((ctypes.c_double * n)(*minus), n)
        assert get_dx(fm, n) == 0
        fp, fm = np.array(fp), np.array(fm)
        fd = (fp - fm) / (2 * h)
        scale = max(1.0, np.abs(fd).max())
        assert np.abs(dd - fd).max() <= 1e-6 * scale, (STATES[j], dd, fd)
    m.terminate()
    m.freeInstance()
