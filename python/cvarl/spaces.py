"""Observation and action spaces: gymnasium.spaces objects when gymnasium is
importable, otherwise these plain equivalents with the same attributes
(shape, dtype, n, low, high, contains, sample)."""
import numpy as np

try:  # pragma: no cover - gymnasium is optional
    import gymnasium as _gym
except ImportError:  # the plain path
    _gym = None

__all__ = ["Box", "Discrete", "box", "discrete", "HAVE_GYMNASIUM"]

HAVE_GYMNASIUM = _gym is not None


class Discrete:
    """Integers 0 .. n-1 (gymnasium.spaces.Discrete's attributes)."""

    def __init__(self, n):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)

    def contains(self, x):
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def sample(self, rng=None):
        rng = rng if rng is not None else np.random.default_rng()
        return int(rng.integers(self.n))

    def __eq__(self, other):
        return isinstance(other, Discrete) and other.n == self.n

    def __repr__(self):
        return f"Discrete({self.n})"


class Box:
    """Arrays of `shape` between low and high (gymnasium.spaces.Box's attributes)."""

    def __init__(self, low, high, shape, dtype=np.float64):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def sample(self, rng=None):
        rng = rng if rng is not None else np.random.default_rng()
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return rng.uniform(lo, hi).astype(self.dtype)

    def __eq__(self, other):
        return (isinstance(other, Box) and other.shape == self.shape and
                np.array_equal(other.low, self.low) and np.array_equal(other.high, self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def discrete(n, plain=False):
    """Discrete(n), gymnasium's when importable (and plain is False)."""
    if _gym is not None and not plain:
        return _gym.spaces.Discrete(n)
    return Discrete(n)


def box(low, high, shape, dtype=np.float64, plain=False):
    """Box(low, high, shape, dtype), gymnasium's when importable (and plain is False)."""
    if _gym is not None and not plain:
        return _gym.spaces.Box(low=np.broadcast_to(np.asarray(low, dtype), shape).copy(),
                               high=np.broadcast_to(np.asarray(high, dtype), shape).copy(),
                               shape=shape, dtype=dtype)
    return Box(low, high, shape, dtype)
