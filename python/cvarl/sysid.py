"""CVA identification on numpy arrays (the C++ of ``cvarl identify``).

The model is the innovation form of docs/formats.md, in the data's units::

    x(t+1) = A x + B (u - u_mean) + K e
    y(t)   = C x + D (u - u_mean) + y_mean + e,     cov e = R
"""
import numpy as np

from . import _cvarl

__all__ = ["identify", "load_model", "Model", "Estimator"]


def _as_2d(a, name, names):
    """One episode's array as float64 T x k; ValueError naming `name` and the
    column (`names`, or the default u1.. / y1..)."""
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: not an array of numbers ({exc})") from None
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2:
        raise ValueError(f"{name}: expected a 1-D or 2-D array (rows are time steps), "
                         f"got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        column = names[col] if names is not None and col < len(names) else \
            f"{name[0]}{col + 1}"
        # The message of the CSV reader (`cvarl identify`) after its file:line.
        raise ValueError(f"{name}: row {row}: column '{column}': non-finite value "
                         f"'{arr[row, col]!r}'")
    return arr


def _episodes(u, y, episodes, input_names, output_names):
    """Lists of per-episode u (T x m) and y (T x q) arrays and the names."""
    if isinstance(y, (list, tuple)) and len(y) > 0 and \
            all(isinstance(a, np.ndarray) for a in y):
        ys = list(y)
        us = list(u) if u is not None else [None] * len(ys)
        if episodes is not None:
            raise ValueError("episodes: give either per-episode lists or an episodes array")
        if len(us) != len(ys):
            raise ValueError(f"u has {len(us)} episodes, y has {len(ys)}")
    else:
        ys, us = [y], [u]
    ys = [_as_2d(a, "y" if len(ys) == 1 else f"y[{i}]", output_names) for i, a in enumerate(ys)]
    q = ys[0].shape[1]
    out_u = []
    for i, (a, b) in enumerate(zip(us, ys)):
        label = "u" if len(ys) == 1 else f"u[{i}]"
        out_u.append(np.zeros((b.shape[0], 0)) if a is None else _as_2d(a, label, input_names))
    m = out_u[0].shape[1]
    for i, (a, b) in enumerate(zip(out_u, ys)):
        if a.shape[0] != b.shape[0]:
            raise ValueError(f"episode {i}: u has {a.shape[0]} rows, y has {b.shape[0]}")
        if a.shape[1] != m or b.shape[1] != q:
            raise ValueError(f"episode {i}: {a.shape[1]} inputs and {b.shape[1]} outputs, "
                             f"expected {m} and {q}")
    if episodes is not None:
        ep = np.asarray(episodes)
        if ep.ndim != 1 or ep.shape[0] != ys[0].shape[0]:
            raise ValueError(f"episodes: expected shape ({ys[0].shape[0]},), one value per row, "
                             f"got {ep.shape}")
        # As --episode-column: a change of value starts the next episode.
        cuts = np.flatnonzero(ep[1:] != ep[:-1]) + 1
        ys = np.split(ys[0], cuts)
        out_u = np.split(out_u[0], cuts)
    input_names = list(input_names) if input_names is not None else \
        [f"u{i + 1}" for i in range(m)]
    output_names = list(output_names) if output_names is not None else \
        [f"y{i + 1}" for i in range(q)]
    if len(input_names) != m or len(output_names) != q:
        raise ValueError(f"names: {len(input_names)} input and {len(output_names)} output names "
                         f"for {m} inputs and {q} outputs")
    return out_u, ys, input_names, output_names


def identify(u, y, episodes=None, *, max_lag=None, max_order=None, min_lag=1, ridge=1e-8,
             closed_loop=False, input_names=None, output_names=None):
    """Identify a CVA model: l by the AIC of an ARX model of the past, n by AIC.

    u: inputs, T x m (or T, or None for none); y: outputs, T x q (or T).
    Either may be a list of per-episode numpy arrays instead; or give `episodes`, one
    value per row, whose changes start a new episode (``--episode-column``).
    No identification window straddles two episodes.
    max_lag (default: the largest the data support, at most 40), max_order
    (default min(l q, 30)), min_lag, ridge and closed_loop are the flags of
    ``cvarl identify``. Returns a Model; bad data raise ValueError with the
    command line's message.
    """
    us, ys, inames, onames = _episodes(u, y, episodes, input_names, output_names)
    r = _cvarl.identify(us, ys, inames, onames, int(min_lag),
                        -1 if max_lag is None else int(max_lag),
                        -1 if max_order is None else int(max_order), float(ridge),
                        bool(closed_loop))
    return Model(r.pop("model"), r)


def load_model(path):
    """A model file (``cvarl identify --save``, a run's models/*.json)."""
    return Model(_cvarl.load_model(str(path)))


class Model:
    """A CVA model in innovation form; see the module docstring.

    Attributes: A, B, C, D, K, R (numpy arrays), l, n, m, q, u_mean, y_mean,
    state_map, input_names, output_names, log_det_R, aic. A model from
    identify() also has the search: lags (every l tried), candidates (every n
    at the chosen l, the rows of Table 1), samples, max_lag, max_order,
    lag_at_cap, order_at_cap, canonical_correlations, spectral_radius,
    predictor_radius, stable.
    """

    _FIELDS = ("l", "n", "m", "q", "A", "B", "C", "D", "K", "R", "u_mean", "y_mean",
               "state_map", "input_names", "output_names", "log_det_R", "aic")

    def __init__(self, cpp, search=None):
        self._cpp = cpp
        self.search = search or {}
        for key, value in self.search.items():
            setattr(self, key, value)

    def __getattr__(self, name):
        if name in Model._FIELDS:
            value = getattr(self._cpp, name)
            return np.array(value) if isinstance(value, np.ndarray) else value
        raise AttributeError(name)

    def __repr__(self):
        return (f"Model(l={self.l}, n={self.n}, m={self.m}, q={self.q}, "
                f"log_det_R={self.log_det_R:.4f}, aic={self.aic:.2f})")

    def _uy(self, u, y):
        y = _as_2d(y, "y", self.output_names)
        u = np.zeros((y.shape[0], 0)) if u is None else _as_2d(u, "u", self.input_names)
        self._check(u, y)
        return u, y

    def _check(self, u, y=None):
        if u.shape[1] != self.m:
            raise ValueError(f"u: {u.shape[1]} columns, the model has {self.m} inputs")
        if y is not None:
            if y.shape[1] != self.q:
                raise ValueError(f"y: {y.shape[1]} columns, the model has {self.q} outputs")
            if u.shape[0] != y.shape[0]:
                raise ValueError(f"u has {u.shape[0]} rows, y has {y.shape[0]}")

    def predict(self, u, y):
        """One-step predictions y_hat(t | data to t-1), T x q, of the steady-state
        Kalman predictor from its least-squares initial state (as `cvarl predict`)."""
        u, y = self._uy(u, y)
        return _cvarl.one_step(self._cpp, u, y)[0]

    def simulate(self, u, y=None, x0=None):
        """Free run (simulation) driven by the inputs alone, T x q. The initial
        state is x0, or with y the least-squares one over y, or else zero."""
        if u is None:
            if y is None:
                raise ValueError("simulate: give u, or y for a model without inputs")
            u = np.zeros((np.asarray(y).shape[0], 0))
        u = _as_2d(u, "u", self.input_names) if np.size(u) else np.zeros((len(u), self.m))
        self._check(u)
        if x0 is None:
            x0 = self.initial_state(u, y) if y is not None else np.zeros(self.n)
        x0 = np.asarray(x0, dtype=np.float64).reshape(-1)
        if x0.shape[0] != self.n:
            raise ValueError(f"x0: {x0.shape[0]} entries, the model has order {self.n}")
        return _cvarl.free_run(self._cpp, u, x0)

    def initial_state(self, u, y):
        """The x(0) whose free run fits y best (least squares, each output weighed
        by the inverse of its standard deviation, as ``cvarl predict``)."""
        u, y = self._uy(u, y)
        return _cvarl.initial_state(self._cpp, u, y)

    def errors(self, u, y, episodes=None):
        """One-step and free-run MSE and fit % per output and their means (the
        numbers of ``cvarl predict --json``)."""
        us, ys, _, _ = _episodes(u, y, episodes, self.input_names, self.output_names)
        return _cvarl.evaluate(self._cpp, us, ys)

    def estimator(self):
        """An online state estimator (sysid/estimator.h) of this model."""
        return Estimator(self)

    def to_json(self):
        """The model file's text (``cvarl identify --save``)."""
        return self._cpp.to_json()

    def save(self, path):
        """Writes the model file atomically (the JSON of ``cvarl identify --save``)."""
        self._cpp.save(str(path))

    @staticmethod
    def load(path):
        """Reads and checks a model file."""
        return load_model(path)

    @staticmethod
    def from_json(text, source="<string>"):
        """A model from the text of a model file."""
        return Model(_cvarl.parse_model(text, source))


class Estimator:
    """The steady-state Kalman predictor fed one step at a time:
    observe(y(t)) returns the decision state, then commit(u(t))."""

    def __init__(self, model):
        self.model = model
        self._cpp = _cvarl.OnlineEstimator(model._cpp)

    def reset(self):
        """Trial start: empty history, x = 0."""
        self._cpp.reset()

    def observe(self, y):
        """y(t) observed; returns s(t) = A x(t) + K e(t)."""
        y = np.asarray(y, dtype=np.float64).reshape(-1)
        if y.shape[0] != self.model.q:
            raise ValueError(f"y: {y.shape[0]} entries, the model has {self.model.q} outputs")
        return self._cpp.observe(y)

    def commit(self, u):
        """The action u(t) taken."""
        u = np.asarray(u, dtype=np.float64).reshape(-1)
        if u.shape[0] != self.model.m:
            raise ValueError(f"u: {u.shape[0]} entries, the model has {self.model.m} inputs")
        self._cpp.commit(u)

    @property
    def state(self):
        """x(t), the prior of the current step."""
        return self._cpp.state

    @property
    def steps(self):
        return self._cpp.steps
