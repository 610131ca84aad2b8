"""sfc: soft finger contact, linearized and measured.

The methods of the `sfc` command line on numpy arrays: the paper's polar LP (Zheng & Qian 2005,
steps 1-5 with Step 4 corrected), the direct 1-norm LP, and the exact second-order-cone program.
Answers and error messages are the command line's own: both go through the same Rust code.

    import numpy as np, sfc
    flask = sfc.flask(points=301)
    sol = sfc.Grasp(flask["contacts"]).solve(np.array(flask["wrenches"]), j=10, k=1)
    sol.s, sol.forces.shape   # (301,), (301, 3, 4)

Bad input raises ValueError with a message naming the field or argument. A valid array is always
answered: a row that a method cannot decide has the status "unproven" (or "failed"), with its
message in `Solution.error`, and costs no other row its answer.
"""

import json as _json

import numpy as _np

from . import _sfc
from ._sfc import Solution

__all__ = [
    "Grasp",
    "Solution",
    "flask",
    "load",
    "quality_many",
    "recommend",
    "solve_many",
    "suite",
    "METHODS",
    "FLASK_MODELS",
    "__version__",
]

__version__ = _sfc.__version__
METHODS = tuple(_sfc.METHODS)
FLASK_MODELS = tuple(_sfc.FLASK_MODELS)


def _plain(value):
    """Numpy scalars and arrays in a contact dict become the JSON the scenario file holds."""
    if isinstance(value, _np.ndarray):
        return value.tolist()
    if isinstance(value, _np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not a number or a list of numbers")


def _wrench_array(name, wrenches):
    try:
        return _np.ascontiguousarray(wrenches, dtype=_np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(
            f"{name}: expected an (n, 6) array of numbers, one wrench [fx, fy, fz, mx, my, mz] per row ({e})"
        ) from None


def flask(points=301, model="soft-linear", mu=0.2, mu_s=0.4):
    """The whirling flask of the paper's section 4 (t from 0 to 3 s inclusive), as the dict of the
    scenario file that `sfc scenario flask` writes: `name`, `contacts`, `wrenches`, `times`."""
    if not isinstance(model, str):
        raise ValueError(f"--model: expected one of {', '.join(FLASK_MODELS)}, got {model!r}")
    return _json.loads(_sfc.flask_json(_index("--points", points), model, _number("--mu", mu), _number("--mu-s", mu_s)))


def load(path):
    """The scenario file at `path`, validated as `sfc` validates it, as a dict of its fields."""
    return _json.loads(_sfc.load_json(str(path)))


def suite(random=20):
    """The agreement suite on which the project checks every method against the others: the
    flask cases, `random` seeded random grasps and the ring grasps. One dict per case: `label`,
    `j`, `k` and `scenario` (a scenario file's dict)."""
    return [
        {"label": label, "j": j, "k": k, "scenario": _json.loads(text)}
        for label, j, k, text in _sfc.suite_json(_index("random", random))
    ]


def _index(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, _np.integer)):
        raise ValueError(f"{name}: expected an integer, got {value!r}")
    return int(value)


def _number(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float, _np.integer, _np.floating)):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    return float(value)


def _backend(value):
    if value is not None and not isinstance(value, str):
        raise ValueError(f"--backend: expected a backend's name or None, got {value!r}")
    return value


def _solve_args(method, j, k, backend, warm, bracket, gradient=False):
    """`solve`'s keyword arguments, checked, in the extension's order."""
    return (_method(method), _index("--j", j), _index("--k", k), _backend(backend), bool(warm), bool(bracket), bool(gradient))


def _method(value):
    if not isinstance(value, str):
        raise ValueError(f"--method: expected one of {', '.join(METHODS)}, got {value!r}")
    return value


class Grasp:
    """A grasp: its contacts, validated as the scenario file's `contacts` are (the same fields,
    the same messages). `contacts` is a list of contact dicts, or a scenario dict with a
    `contacts` key (what `flask()` and `load()` return).

    The method objects are built once per (method, j, k, backend, warm, bracket) and kept, so a
    trajectory solved in pieces costs what it costs in one piece."""

    def __init__(self, contacts):
        if isinstance(contacts, dict):
            if "contacts" not in contacts:
                raise ValueError("contacts: expected a list of contact dicts, or a scenario dict with `contacts`")
            contacts = contacts["contacts"]
        if not isinstance(contacts, (list, tuple)):
            raise ValueError(f"contacts: expected a list of contact dicts, got {type(contacts).__name__}")
        try:
            text = _json.dumps({"contacts": list(contacts)}, default=_plain)
        except (TypeError, ValueError) as e:
            raise ValueError(f"contacts: {e}") from None
        self._grasp = _sfc.Grasp(text)

    def __len__(self):
        return len(self._grasp)

    def __repr__(self):
        return f"Grasp({len(self)} contacts)"

    def solve(self, wrenches, method="polar", j=10, k=2, backend=None, warm=True, bracket=False, gradient=False):
        """The least-s contact forces for every row of `wrenches`, an (n, 6) array of external
        wrenches [fx, fy, fz, mx, my, mz] (N, N mm), as `sfc solve --method METHOD --j J --k K
        [--backend B] [--bracket]` gives them.

        Returns a `Solution`: `s` (n,) with NaN where not optimal, `forces` (n, m, 4)
        ([f_n, f_o, f_t, f_s] per contact), `time_ns` (n,) (the solver's own clock), `status`
        ("optimal", "infeasible", "unproven" or "failed" per row), `error` (the method's message
        where unproven or failed, else None), `certificate` (n, 6), `iterations`, `pivots`, and
        with `bracket=True` `s_lower` and `gap` (n,). With `gradient=True` (`sfc solve
        --gradient`): `grad_wrench` (n, 6), `grad_position` (n, m, 3), `grad_normal` (n, m, 3),
        `grad_mu` (n, m) and `grad_mu_s` (n, m), the derivatives of `s` with respect to those
        fields as given (NaN where not optimal or where a model has no such coefficient), and
        `subgradient` (True where the optimum is degenerate). The GIL is released while Rust
        works."""
        return self._grasp.solve(_wrench_array("wrenches", wrenches), *_solve_args(method, j, k, backend, warm, bracket, gradient))

    def inspect(self, j=10, k=2):
        """`sfc inspect`'s report as a dict: per contact its model, frame, edges and grasp matrix,
        and `W`, the primitive wrenches (eq. 14), one row each."""
        return _json.loads(self._grasp.inspect_json(_index("--j", j), _index("--k", k)))

    def quality(self, j=10, k=2, exact=False, tolerance=1e-3, length=None, gradient=False):
        """`sfc quality`'s report as a dict: Ferrari and Canny's Q1 of the grasp (the radius of the
        largest ball of wrenches, moments over `length` mm, that total normal force 1 resists),
        exact for the linearized cones (`q1`, `worst_wrench`, `vertex`, `mu_scale`,
        `mu_s_scale`), or with `exact=True` bracketed for the exact cones to `tolerance`
        (`q1_lower`, `q1_upper`, `upper_point`, `mu_scale_lower`, `mu_scale_upper`, ...).
        With `gradient=True` also Q1's derivative with respect to each contact's fields:
        `grad_position (m, 3)`, `grad_normal (m, 3)`, `grad_mu (m,)`, `grad_mu_s (m,)` (NaN
        where the model has no such coefficient; all None where the grasp is not force closure)
        and `subgradient` (the optimum behind it is degenerate)."""
        report = _json.loads(
            self._grasp.quality_json(*_quality_args(j, k, exact, tolerance, length, gradient))
        )
        return _with_gradient_arrays(report, gradient)

    def closure(self, j=10, k=2):
        """`sfc closure`'s report as a dict: `force_closure`, `primitive_wrenches`, `j`, `k`,
        `force_margin`, `moment_margin`, `directions`."""
        return _json.loads(self._grasp.closure_json(_index("--j", j), _index("--k", k)))


def _grasp_of(name, grasp):
    if isinstance(grasp, Grasp):
        return grasp
    try:
        return Grasp(grasp)
    except ValueError as e:
        raise ValueError(f"{name}: {e}") from None


def recommend(grasp, wrenches, tolerance=0.01, exact=False, j_max=128, k_max=12, max_edges=1024):
    """`sfc recommend`'s report as a dict: the cheapest (J, K) whose certified gap (with
    `exact=True`, whose true excess over the exact SOCP) is at most `tolerance` on every wrench.
    `grasp` is a `Grasp` or what `Grasp()` takes."""
    g = _grasp_of("grasp", grasp)
    return _json.loads(
        g._grasp.recommend_json(
            _wrench_array("wrenches", wrenches),
            _number("--tolerance", tolerance),
            bool(exact),
            _index("--j-max", j_max),
            _index("--k-max", k_max),
            _index("--max-edges", max_edges),
        )
    )


def _quality_args(j, k, exact, tolerance, length, gradient):
    """`quality`'s keyword arguments, checked, in the extension's order."""
    return (
        _index("--j", j),
        _index("--k", k),
        bool(exact),
        _number("--tolerance", tolerance),
        None if length is None else _number("--length", length),
        bool(gradient),
    )


def _with_gradient_arrays(report, gradient):
    """A quality report's `grad` as arrays (`grad_position`, `grad_normal`, `grad_mu`,
    `grad_mu_s`) and `subgradient`, where `gradient` was asked for."""
    if not gradient:
        return report
    grad = report.pop("grad", None)
    report["subgradient"] = report.pop("gradient", None) == "subgradient"
    for key in ("position", "normal", "mu", "mu_s"):
        report[f"grad_{key}"] = (
            None
            if grad is None
            else _np.array([_np.nan if x is None else x for x in grad[key]], dtype=float)
            if key in ("mu", "mu_s")
            else _np.array(grad[key], dtype=float).reshape(-1, 3)
        )
    return report


def quality_many(grasps, j=10, k=2, exact=False, tolerance=1e-3, length=None, gradient=False, threads=None):
    """`Grasp.quality` for many grasps at once, in parallel on `threads` threads (default: all
    cores), the GIL released. Returns one dict per grasp, in order."""
    grasps = [_grasp_of(f"grasps[{i}]", g) for i, g in enumerate(grasps)]
    texts = _sfc.quality_many(
        [g._grasp for g in grasps],
        *_quality_args(j, k, exact, tolerance, length, gradient),
        None if threads is None else _index("--threads", threads),
    )
    return [_with_gradient_arrays(_json.loads(t), gradient) for t in texts]


def solve_many(grasps, wrenches_list, method="polar", j=10, k=2, backend=None, warm=True, bracket=False, gradient=False, threads=None):
    """`Grasp.solve` for many grasps at once: `grasps[i]` (a `Grasp` or what `Grasp()` takes) with
    `wrenches_list[i]`, in parallel over grasps on `threads` threads (default: all cores), the GIL
    released. Returns one `Solution` per grasp, in order; equal to solving them one by one."""
    grasps = [_grasp_of(f"grasps[{i}]", g) for i, g in enumerate(grasps)]
    arrays = [_wrench_array(f"wrenches_list[{i}]", w) for i, w in enumerate(wrenches_list)]
    return _sfc.solve_many(
        [g._grasp for g in grasps],
        arrays,
        *_solve_args(method, j, k, backend, warm, bracket, gradient),
        None if threads is None else _index("--threads", threads),
    )
