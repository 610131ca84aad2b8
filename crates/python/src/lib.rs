//! `sfc._sfc`: the extension module under the Python package `sfc` (python/sfc/__init__.py).
//!
//! Every answer comes from the command line's own [`sfc_cli::Solver`] (the same method objects,
//! the same judging of an answer, the same messages), so a Python user and a shell user get the
//! same numbers and the same errors. What this module adds is the numpy edge: wrenches arrive as
//! one `(n, 6)` array, answers leave as arrays filled while the GIL is released, and a grasp keeps
//! its method objects between calls (built once per `(method, J, K, backend, ...)`).

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use sfc_cli::{Failure, Method, SendSolver, SolveSpec, Verdict};
use sfc_core::{Contact, Wrench};
use std::collections::HashMap;
use std::sync::Mutex;

/// A [`Failure`] as Python sees it: the user's input is a `ValueError`, ours a `RuntimeError`.
fn raise(f: Failure) -> PyErr {
    match f {
        Failure::Input(m) => PyValueError::new_err(m),
        Failure::Internal(m) => PyRuntimeError::new_err(m),
    }
}

/// A count argument (`j`, `k`, `points`, ...) that Python gives as any integer: a negative one is
/// refused with the flag-like name, as the command line refuses it.
fn count(flag: &str, v: i64) -> Result<usize, Failure> {
    usize::try_from(v)
        .map_err(|_| Failure::Input(format!("{flag}: must be a nonnegative integer, got {v}")))
}

/// The wrenches of an `(n, 6)` array, each checked as the scenario file's loader checks it.
fn wrenches_of(name: &str, a: &PyReadonlyArrayDyn<'_, f64>) -> Result<Vec<Wrench>, Failure> {
    let view = a.as_array();
    let shape = view.shape();
    if shape.len() != 2 || shape[1] != 6 {
        let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
        return Err(Failure::Input(format!(
            "{name}: expected an (n, 6) array, one wrench [fx, fy, fz, mx, my, mz] per row, got shape ({})",
            dims.join(", ")
        )));
    }
    let mut out = Vec::with_capacity(shape[0]);
    for (i, row) in view.outer_iter().enumerate() {
        let mut w = [0.0; 6];
        for (c, x) in row.iter().enumerate() {
            w[c] = *x;
        }
        sfc_scenarios::check_wrench(i, &w).map_err(|e| Failure::Input(format!("{name}: {e}")))?;
        out.push(Wrench::from(w));
    }
    Ok(out)
}

/// A grasp: validated contacts and the method objects built for them so far.
#[pyclass(frozen, module = "sfc._sfc", name = "Grasp")]
struct PyGrasp {
    contacts: Vec<Contact>,
    /// Idle method objects by what built them; a solve takes one (or builds one) and gives it back,
    /// so two threads can solve on one grasp at once.
    pool: Mutex<HashMap<SolveSpec, Vec<SendSolver>>>,
}

/// What one solve produced, before it becomes numpy arrays.
struct Answers {
    method: String,
    s: Vec<f64>,
    forces: Vec<f64>,
    time_ns: Vec<f64>,
    status: Vec<&'static str>,
    error: Vec<Option<String>>,
    iterations: Vec<i64>,
    pivots: Vec<i64>,
    certificate: Vec<f64>,
    s_lower: Option<Vec<f64>>,
    gap: Option<Vec<f64>>,
    grad: Option<GradArrays>,
}

/// With `gradient=True`: the gradient of every optimal row, NaN elsewhere (and where a model has
/// no such coefficient), row-major as the arrays' shapes give.
struct GradArrays {
    wrench: Vec<f64>,
    position: Vec<f64>,
    normal: Vec<f64>,
    mu: Vec<f64>,
    mu_s: Vec<f64>,
    subgradient: Vec<bool>,
}

impl GradArrays {
    fn with_capacity(n: usize, m: usize) -> Self {
        GradArrays {
            wrench: Vec::with_capacity(n * 6),
            position: Vec::with_capacity(n * m * 3),
            normal: Vec::with_capacity(n * m * 3),
            mu: Vec::with_capacity(n * m),
            mu_s: Vec::with_capacity(n * m),
            subgradient: Vec::with_capacity(n),
        }
    }

    /// One row: the point's gradient, or NaN for `m` contacts.
    fn push(&mut self, g: Option<&(sfc_core::gradient::Gradient, bool)>, m: usize) {
        match g {
            Some((g, degenerate)) => {
                self.wrench.extend_from_slice(&g.wrench);
                for c in &g.contacts {
                    self.position.extend_from_slice(&c.position);
                    self.normal.extend_from_slice(&c.normal);
                    self.mu.push(c.mu.unwrap_or(f64::NAN));
                    self.mu_s.push(c.mu_s.unwrap_or(f64::NAN));
                }
                self.subgradient.push(*degenerate);
            }
            None => {
                self.wrench.extend_from_slice(&[f64::NAN; 6]);
                self.position.extend(std::iter::repeat_n(f64::NAN, m * 3));
                self.normal.extend(std::iter::repeat_n(f64::NAN, m * 3));
                self.mu.extend(std::iter::repeat_n(f64::NAN, m));
                self.mu_s.extend(std::iter::repeat_n(f64::NAN, m));
                self.subgradient.push(false);
            }
        }
    }
}

impl PyGrasp {
    fn take(&self, spec: &SolveSpec) -> Result<SendSolver, Failure> {
        let idle = self
            .pool
            .lock()
            .map_err(|_| Failure::Internal("a solve on this grasp panicked".to_string()))?
            .get_mut(spec)
            .and_then(Vec::pop);
        match idle {
            Some(s) => Ok(s),
            None => SendSolver::new(&self.contacts, spec),
        }
    }

    fn give_back(&self, spec: SolveSpec, solver: SendSolver) {
        if let Ok(mut pool) = self.pool.lock() {
            pool.entry(spec).or_default().push(solver);
        }
    }

    /// Every wrench through one method object; `Failure` names the wrench.
    fn run(&self, spec: &SolveSpec, wrenches: &[Wrench]) -> Result<Answers, Failure> {
        let mut solver = self.take(spec)?;
        let m = self.contacts.len();
        let n = wrenches.len();
        let mut a = Answers {
            method: solver.name().to_string(),
            s: Vec::with_capacity(n),
            forces: Vec::with_capacity(n * m * 4),
            time_ns: Vec::with_capacity(n),
            status: Vec::with_capacity(n),
            error: Vec::with_capacity(n),
            iterations: Vec::with_capacity(n),
            pivots: Vec::with_capacity(n),
            certificate: Vec::with_capacity(n * 6),
            s_lower: spec.bracket.then(|| Vec::with_capacity(n)),
            gap: spec.bracket.then(|| Vec::with_capacity(n)),
            grad: spec.gradient.then(|| GradArrays::with_capacity(n, m)),
        };
        for w in wrenches {
            // Every row is answered: a point the method cannot answer gets its status and
            // message, and the rows after it are solved as usual.
            let p = solver.point(w);
            a.time_ns.push(p.time_ns);
            a.status.push(p.verdict.status());
            a.error.push(p.verdict.error().map(str::to_string));
            match &p.verdict {
                Verdict::Optimal(d) => {
                    a.s.push(d.s);
                    for f in &d.forces {
                        a.forces.extend_from_slice(f);
                    }
                    a.iterations.push(d.counters.iterations as i64);
                    a.pivots.push(d.counters.pivots as i64);
                    a.certificate.extend_from_slice(&[f64::NAN; 6]);
                }
                other => {
                    a.s.push(f64::NAN);
                    a.forces.extend(std::iter::repeat_n(f64::NAN, m * 4));
                    a.iterations.push(0);
                    a.pivots.push(0);
                    match other {
                        Verdict::Infeasible { certificate } => {
                            a.certificate.extend(certificate.iter().copied())
                        }
                        _ => a.certificate.extend_from_slice(&[f64::NAN; 6]),
                    }
                }
            }
            if let Some(g) = a.grad.as_mut() {
                g.push(p.gradient.as_ref(), m);
            }
            if let Some(b) = p.bracket {
                if let Some(v) = a.s_lower.as_mut() {
                    v.push(b.s_lower.unwrap_or(f64::NAN));
                }
                if let Some(v) = a.gap.as_mut() {
                    v.push(b.gap.unwrap_or(f64::NAN));
                }
            }
        }
        self.give_back(spec.clone(), solver);
        Ok(a)
    }
}

/// Builds the spec of `solve`'s keyword arguments; every refusal names the argument as the
/// command line's flag.
fn spec_of(
    method: &str,
    j: i64,
    k: i64,
    backend: Option<String>,
    warm: bool,
    bracket: bool,
    gradient: bool,
) -> Result<SolveSpec, Failure> {
    let spec = SolveSpec {
        method: Method::from_name(method)?,
        backend,
        j: count("--j", j)?,
        k: count("--k", k)?,
        paper_step4: false,
        warm,
        bracket,
        gradient,
    };
    // The CLI's own check of every flag (J, K, the backend's name), before any grasp is seen.
    spec.validate()?;
    Ok(spec)
}

#[pymethods]
impl PyGrasp {
    /// A grasp of `contacts_json`, a JSON document `{"contacts": [...]}` in the scenario file's
    /// form (the package's `Grasp` builds it from a list of dicts).
    #[new]
    fn new(contacts_json: &str) -> PyResult<Self> {
        // The scenario file's own messages (`contacts[1].mu: ...`), without a file name.
        let s = sfc_scenarios::Scenario::from_json(contacts_json)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyGrasp {
            contacts: s.contacts,
            pool: Mutex::new(HashMap::new()),
        })
    }

    /// The number of contacts.
    fn __len__(&self) -> usize {
        self.contacts.len()
    }

    /// The least-s forces for every row of `wrenches` (see the package's `Grasp.solve`).
    #[pyo3(signature = (wrenches, method, j, k, backend, warm, bracket, gradient))]
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        py: Python<'_>,
        wrenches: PyReadonlyArrayDyn<'_, f64>,
        method: &str,
        j: i64,
        k: i64,
        backend: Option<String>,
        warm: bool,
        bracket: bool,
        gradient: bool,
    ) -> PyResult<Solution> {
        let spec = spec_of(method, j, k, backend, warm, bracket, gradient).map_err(raise)?;
        let w = wrenches_of("wrenches", &wrenches).map_err(raise)?;
        drop(wrenches);
        let answers = py.detach(|| self.run(&spec, &w)).map_err(raise)?;
        Solution::new(py, answers, w.len(), self.contacts.len())
    }

    /// `sfc closure`'s report as JSON text.
    fn closure_json(&self, py: Python<'_>, j: i64, k: i64) -> PyResult<String> {
        let (j, k) = (
            count("--j", j).map_err(raise)?,
            count("--k", k).map_err(raise)?,
        );
        py.detach(|| sfc_cli::closure_report(&self.contacts, j, k))
            .map(|v| v.to_string())
            .map_err(raise)
    }

    /// `sfc inspect`'s report as JSON text.
    fn inspect_json(&self, j: i64, k: i64) -> PyResult<String> {
        let (j, k) = (
            count("--j", j).map_err(raise)?,
            count("--k", k).map_err(raise)?,
        );
        sfc_cli::inspect_report("", &self.contacts, j, k)
            .map(|v| v.to_string())
            .map_err(raise)
    }

    /// `sfc quality`'s report as JSON text.
    #[allow(clippy::too_many_arguments)]
    fn quality_json(
        &self,
        py: Python<'_>,
        j: i64,
        k: i64,
        exact: bool,
        tolerance: f64,
        length: Option<f64>,
        gradient: bool,
    ) -> PyResult<String> {
        let spec = quality_spec(j, k, exact, tolerance, length, gradient).map_err(raise)?;
        py.detach(|| sfc_cli::quality_report(&self.contacts, &spec))
            .map(|v| v.to_string())
            .map_err(raise)
    }

    /// `sfc recommend`'s report as JSON text.
    #[allow(clippy::too_many_arguments)]
    fn recommend_json(
        &self,
        py: Python<'_>,
        wrenches: PyReadonlyArrayDyn<'_, f64>,
        tolerance: f64,
        exact: bool,
        j_max: i64,
        k_max: i64,
        max_edges: i64,
    ) -> PyResult<String> {
        let limits = sfc_study::certify::Limits {
            j_max: count("--j-max", j_max).map_err(raise)?,
            k_max: count("--k-max", k_max).map_err(raise)?,
            max_edges: count("--max-edges", max_edges).map_err(raise)?,
        };
        let w = wrenches_of("wrenches", &wrenches).map_err(raise)?;
        drop(wrenches);
        py.detach(|| {
            sfc_cli::recommend_report("wrenches", &self.contacts, &w, tolerance, exact, limits)
        })
        .map(|v| v.to_string())
        .map_err(raise)
    }
}

/// The answers of one solve, as numpy arrays (see the package's documentation of `Solution`).
#[pyclass(frozen, module = "sfc._sfc")]
struct Solution {
    /// The method's name, as `sfc solve` prints it.
    #[pyo3(get)]
    method: String,
    /// `(n,)`: `s` (N), NaN where the wrench cannot be balanced.
    #[pyo3(get)]
    s: Py<PyArray1<f64>>,
    /// `(n, m, 4)`: `[f_n, f_o, f_t, f_s]` per contact in its frame, NaN where infeasible.
    #[pyo3(get)]
    forces: Py<PyArray3<f64>>,
    /// `(n,)`: the solver's own time per wrench (ns).
    #[pyo3(get)]
    time_ns: Py<PyArray1<f64>>,
    /// Per wrench: `"optimal"`, `"infeasible"`, `"unproven"` (the method can decide neither
    /// way) or `"failed"` (it failed numerically), the words of `sfc solve`.
    #[pyo3(get)]
    status: Vec<&'static str>,
    /// Per wrench: the method's message where the status is `unproven` or `failed`, else `None`.
    #[pyo3(get)]
    error: Vec<Option<String>>,
    /// `(n,)`: interior-point iterations.
    #[pyo3(get)]
    iterations: Py<PyArray1<i64>>,
    /// `(n,)`: simplex pivots or active-set changes.
    #[pyo3(get)]
    pivots: Py<PyArray1<i64>>,
    /// `(n, 6)`: where a wrench cannot be balanced, the point `u` of the polar set that proves it
    /// (NaN elsewhere, and where the method found none).
    #[pyo3(get)]
    certificate: Py<PyArray2<f64>>,
    /// `(n,)` with `bracket=True`: `s` on the circumscribed cones, a lower bound on the exact
    /// least `s` (NaN where they cannot balance the wrench either); `None` otherwise.
    #[pyo3(get)]
    s_lower: Option<Py<PyArray1<f64>>>,
    /// `(n,)` with `bracket=True`: the certified gap `s / s_lower - 1` (inf where only the
    /// circumscribed cones balance the wrench, NaN where neither does); `None` otherwise.
    #[pyo3(get)]
    gap: Option<Py<PyArray1<f64>>>,
    /// `(n, 6)` with `gradient=True`: `ds / dw_ext` (NaN where not optimal); `None` otherwise.
    #[pyo3(get)]
    grad_wrench: Option<Py<PyArray2<f64>>>,
    /// `(n, m, 3)` with `gradient=True`: `ds / d position` per contact.
    #[pyo3(get)]
    grad_position: Option<Py<PyArray3<f64>>>,
    /// `(n, m, 3)` with `gradient=True`: `ds / d normal` per contact, the normal as given.
    #[pyo3(get)]
    grad_normal: Option<Py<PyArray3<f64>>>,
    /// `(n, m)` with `gradient=True`: `ds / d mu` (NaN for a frictionless contact).
    #[pyo3(get)]
    grad_mu: Option<Py<PyArray2<f64>>>,
    /// `(n, m)` with `gradient=True`: `ds / d mu_s` (NaN where the model has no spin friction).
    #[pyo3(get)]
    grad_mu_s: Option<Py<PyArray2<f64>>>,
    /// Per wrench with `gradient=True`: whether the optimum is degenerate, so that the gradient
    /// is one subgradient.
    #[pyo3(get)]
    subgradient: Option<Vec<bool>>,
}

impl Solution {
    fn new(py: Python<'_>, a: Answers, n: usize, m: usize) -> PyResult<Solution> {
        let shape_err = |e: numpy::ndarray::ShapeError| PyRuntimeError::new_err(e.to_string());
        let mut grad = a.grad;
        let take = std::mem::take::<Vec<f64>>;
        use numpy::ndarray::{Ix2, Ix3};
        Ok(Solution {
            method: a.method,
            s: a.s.into_pyarray(py).unbind(),
            forces: Array3::from_shape_vec((n, m, 4), a.forces)
                .map_err(shape_err)?
                .into_pyarray(py)
                .unbind(),
            time_ns: a.time_ns.into_pyarray(py).unbind(),
            status: a.status,
            error: a.error,
            iterations: a.iterations.into_pyarray(py).unbind(),
            pivots: a.pivots.into_pyarray(py).unbind(),
            certificate: Array2::from_shape_vec((n, 6), a.certificate)
                .map_err(shape_err)?
                .into_pyarray(py)
                .unbind(),
            s_lower: a.s_lower.map(|v| v.into_pyarray(py).unbind()),
            gap: a.gap.map(|v| v.into_pyarray(py).unbind()),
            grad_wrench: grad_array(py, grad.as_mut().map(|g| take(&mut g.wrench)), Ix2(n, 6))?,
            grad_position: grad_array(
                py,
                grad.as_mut().map(|g| take(&mut g.position)),
                Ix3(n, m, 3),
            )?,
            grad_normal: grad_array(py, grad.as_mut().map(|g| take(&mut g.normal)), Ix3(n, m, 3))?,
            grad_mu: grad_array(py, grad.as_mut().map(|g| take(&mut g.mu)), Ix2(n, m))?,
            grad_mu_s: grad_array(py, grad.as_mut().map(|g| take(&mut g.mu_s)), Ix2(n, m))?,
            subgradient: grad.map(|g| g.subgradient),
        })
    }
}

/// An optional gradient array of `shape`, the vector moved in.
fn grad_array<D: numpy::ndarray::Dimension>(
    py: Python<'_>,
    v: Option<Vec<f64>>,
    shape: D,
) -> PyResult<Option<Py<numpy::PyArray<f64, D>>>> {
    v.map(|v| {
        numpy::ndarray::Array::from_shape_vec(shape, v)
            .map(|a| a.into_pyarray(py).unbind())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    })
    .transpose()
}

#[pymethods]
impl Solution {
    fn __len__(&self) -> usize {
        self.status.len()
    }

    fn __repr__(&self) -> String {
        let count = |word: &str| self.status.iter().filter(|s| **s == word).count();
        format!(
            "Solution(method={:?}, points={}, optimal={}, infeasible={}, unproven={}, failed={})",
            self.method,
            self.status.len(),
            count("optimal"),
            count("infeasible"),
            count("unproven"),
            count("failed")
        )
    }
}

/// Many grasps at once, in parallel over grasps (rayon), the GIL released. Every input is checked
/// before any work; a method's failure names the grasp and the wrench.
#[pyfunction]
#[pyo3(signature = (grasps, wrenches_list, method, j, k, backend, warm, bracket, gradient, threads))]
#[allow(clippy::too_many_arguments)]
fn solve_many(
    py: Python<'_>,
    grasps: Vec<Py<PyGrasp>>,
    wrenches_list: Vec<PyReadonlyArrayDyn<'_, f64>>,
    method: &str,
    j: i64,
    k: i64,
    backend: Option<String>,
    warm: bool,
    bracket: bool,
    gradient: bool,
    threads: Option<i64>,
) -> PyResult<Vec<Solution>> {
    if grasps.len() != wrenches_list.len() {
        return Err(PyValueError::new_err(format!(
            "wrenches_list: {} arrays for {} grasps; give one (n, 6) array per grasp",
            wrenches_list.len(),
            grasps.len()
        )));
    }
    let spec = spec_of(method, j, k, backend, warm, bracket, gradient).map_err(raise)?;
    let threads = threads_arg(threads)?;
    let wrenches = wrenches_list
        .iter()
        .enumerate()
        .map(|(i, a)| wrenches_of(&format!("wrenches_list[{i}]"), a))
        .collect::<Result<Vec<_>, _>>()
        .map_err(raise)?;
    drop(wrenches_list);
    let work = |g: &PyGrasp, i: usize, w: &[Wrench]| g.run(&spec, w).map_err(|e| in_grasp(i, e));
    let answers: Result<Vec<Answers>, Failure> = py.detach(|| {
        let all = || {
            grasps
                .par_iter()
                .zip(wrenches.par_iter())
                .enumerate()
                .map(|(i, (g, w))| work(g.get(), i, w))
                .collect()
        };
        on_threads(threads, all)
    });
    answers
        .map_err(raise)?
        .into_iter()
        .zip(grasps.iter().zip(&wrenches))
        .map(|(a, (g, w))| Solution::new(py, a, w.len(), g.get().contacts.len()))
        .collect()
}

/// The quality's arguments as `sfc quality`'s flags, checked.
fn quality_spec(
    j: i64,
    k: i64,
    exact: bool,
    tolerance: f64,
    length: Option<f64>,
    gradient: bool,
) -> Result<sfc_cli::QualitySpec, Failure> {
    let spec = sfc_cli::QualitySpec {
        j: count("--j", j)?,
        k: count("--k", k)?,
        exact,
        tolerance,
        length,
        gradient,
    };
    spec.validate()?;
    Ok(spec)
}

/// `threads=` of the functions over many grasps: `None` (all cores) or at least 1.
fn threads_arg(threads: Option<i64>) -> PyResult<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(t) if t >= 1 => Ok(Some(t as usize)),
        Some(t) => Err(PyValueError::new_err(format!(
            "--threads: must be at least 1, got {t}"
        ))),
    }
}

/// A failure on grasp `i` of a list, its message prefixed with `grasps[i]`.
fn in_grasp(i: usize, e: Failure) -> Failure {
    match e {
        Failure::Input(m) => Failure::Input(format!("grasps[{i}]: {m}")),
        Failure::Internal(m) => Failure::Internal(format!("grasps[{i}]: {m}")),
    }
}

/// Runs `all` on rayon's global pool, or on a pool of `threads` threads.
fn on_threads<T: Send>(
    threads: Option<usize>,
    all: impl FnOnce() -> Result<T, Failure> + Send,
) -> Result<T, Failure> {
    match threads {
        None => all(),
        Some(t) => rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| Failure::Internal(format!("thread pool: {e}")))?
            .install(all),
    }
}

/// `sfc quality` for many grasps at once, in parallel (rayon), the GIL released: one report (JSON
/// text) per grasp, in order.
#[pyfunction]
#[pyo3(signature = (grasps, j, k, exact, tolerance, length, gradient, threads))]
#[allow(clippy::too_many_arguments)]
fn quality_many(
    py: Python<'_>,
    grasps: Vec<Py<PyGrasp>>,
    j: i64,
    k: i64,
    exact: bool,
    tolerance: f64,
    length: Option<f64>,
    gradient: bool,
    threads: Option<i64>,
) -> PyResult<Vec<String>> {
    let spec = quality_spec(j, k, exact, tolerance, length, gradient).map_err(raise)?;
    let threads = threads_arg(threads)?;
    let reports: Result<Vec<String>, Failure> = py.detach(|| {
        let all = || {
            grasps
                .par_iter()
                .enumerate()
                .map(|(i, g)| {
                    sfc_cli::quality_report(&g.get().contacts, &spec)
                        .map(|v| v.to_string())
                        .map_err(|e| in_grasp(i, e))
                })
                .collect()
        };
        on_threads(threads, all)
    });
    reports.map_err(raise)
}

/// `sfc scenario flask`'s file as JSON text.
#[pyfunction]
fn flask_json(points: i64, model: &str, mu: f64, mu_s: f64) -> PyResult<String> {
    let points = count("--points", points).map_err(raise)? as u64;
    sfc_cli::flask_json(points, model, mu, mu_s).map_err(raise)
}

/// Validates the scenario file at `path` as `sfc` does; returns its text.
#[pyfunction]
fn load_json(path: &str) -> PyResult<String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| PyValueError::new_err(format!("{path}: {e}")))?;
    sfc_cli::input::parse(path, &text).map_err(raise)?;
    Ok(text)
}

/// The agreement suite (the flask cases, `random` seeded random grasps, the rings): per case its
/// label, `J`, `K` and scenario file as JSON text.
#[pyfunction]
fn suite_json(random: i64) -> PyResult<Vec<(String, usize, usize, String)>> {
    let random = count("random", random).map_err(raise)? as u64;
    let mut cases = sfc_scenarios::suite::flask_cases();
    cases.extend(sfc_scenarios::suite::random_cases(random));
    cases.extend(sfc_scenarios::suite::ring_cases());
    Ok(cases
        .into_iter()
        .map(|c| {
            let s = sfc_scenarios::Scenario {
                name: c.label.clone(),
                contacts: c.contacts,
                wrenches: c.wrenches,
                times: None,
            };
            (c.label, c.j, c.k, s.to_json())
        })
        .collect())
}

/// The extension module.
#[pymodule]
fn _sfc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyGrasp>()?;
    m.add_class::<Solution>()?;
    m.add_function(wrap_pyfunction!(solve_many, m)?)?;
    m.add_function(wrap_pyfunction!(quality_many, m)?)?;
    m.add_function(wrap_pyfunction!(flask_json, m)?)?;
    m.add_function(wrap_pyfunction!(load_json, m)?)?;
    m.add_function(wrap_pyfunction!(suite_json, m)?)?;
    m.add("METHODS", sfc_cli::solve::METHODS.to_vec())?;
    m.add("FLASK_MODELS", sfc_cli::FLASK_MODELS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
