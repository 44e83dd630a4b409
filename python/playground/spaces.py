"""Gymnasium's Box space semantics, without depending on Gymnasium (not packaged in Debian).

A Box is the set of arrays of one shape and dtype with low <= x <= high elementwise; bounds may be
infinite. sample() draws as gymnasium.spaces.Box does: uniform on bounded dimensions, normal on
unbounded ones, shifted exponential on half-bounded ones; seed(s) makes it reproducible.
"""
import numpy as np

__all__ = ["Box"]


class Box:
    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        self._shape = tuple(int(n) for n in shape)
        self.low = np.full(self._shape, low, dtype=self.dtype) if np.isscalar(low) else np.asarray(low, self.dtype)
        self.high = np.full(self._shape, high, dtype=self.dtype) if np.isscalar(high) else np.asarray(high, self.dtype)
        if self.low.shape != self._shape or self.high.shape != self._shape:
            raise ValueError(f"Box: low {self.low.shape} and high {self.high.shape} must have shape {self._shape}")
        if np.any(self.low > self.high):
            raise ValueError("Box: low must be <= high")
        self.low.setflags(write=False)
        self.high.setflags(write=False)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds the sampler (numpy's default Generator); returns [seed] like Gymnasium."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def is_bounded(self, manner="both"):
        below = bool(np.all(np.isfinite(self.low)))
        above = bool(np.all(np.isfinite(self.high)))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError("manner must be 'both', 'below' or 'above'")

    def sample(self):
        """One element of the space (Gymnasium's rules; integer dtypes are rounded down)."""
        rng = self.np_random
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        x = np.empty(self._shape, dtype=np.float64)
        fin_lo, fin_hi = np.isfinite(lo), np.isfinite(hi)
        both, none = fin_lo & fin_hi, ~fin_lo & ~fin_hi
        only_lo, only_hi = fin_lo & ~fin_hi, ~fin_lo & fin_hi
        if self.dtype.kind in "iu":
            hi = np.where(fin_hi, hi + 1, hi)
        x[none] = rng.normal(size=int(none.sum()))
        x[only_lo] = lo[only_lo] + rng.exponential(size=int(only_lo.sum()))
        x[only_hi] = hi[only_hi] - rng.exponential(size=int(only_hi.sum()))
        x[both] = rng.uniform(lo[both], hi[both], size=int(both.sum()))
        if self.dtype.kind in "iu":
            x = np.floor(x)
            x = np.clip(x, lo, self.high.astype(np.float64))
        return x.astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self._shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    __contains__ = contains

    def __eq__(self, other):
        return (
            isinstance(other, Box)
            and self._shape == other._shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )

    def __repr__(self):
        if np.all(self.low == self.low.flat[0]) and np.all(self.high == self.high.flat[0]):
            lo, hi = self.low.flat[0], self.high.flat[0]
        else:
            lo, hi = self.low, self.high
        return f"Box({lo}, {hi}, {self._shape}, {self.dtype})"
