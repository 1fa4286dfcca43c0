"""Emergent muscle synergies: common fragments of the stored co-activation patterns.

Diamond & Holland (2014) ran a factor analysis on the co-activation patterns the learner kept and
found 13 common fragments; driven as units, the same learner learned faster and better. This
module does that analysis on a SAR store and writes a synergy file the learner can read back
(`SynergyBasis`, used by `learner.synergy_learner.SynergyLearner`).

Data: one row per stage of every stored action (its weights w, one column per motor).

Number of synergies k (the stated criterion): Horn's parallel analysis. The eigenvalues of the
patterns' correlation matrix are compared, rank by rank, with the 95th percentile of the
eigenvalues of `n_iter` copies of the data whose columns were shuffled independently (seeded),
which keeps every motor's distribution but destroys co-activation. k is the number of leading
eigenvalues above their threshold (at least 1). Motors that never vary are left out of the
correlation and get zero weight in every synergy.

Methods:

* ``fa``: sklearn FactorAnalysis on the standardised patterns with varimax rotation. Loadings
  are turned back into motor units (times each motor's standard deviation). Curve: the share of
  the total standardised variance the k common factors explain (sum of squared loadings / n),
  for k = 1..n.
* ``nmf``: sklearn NMF on the patterns with each motor split into a + and a - column
  ([max(w, 0), max(-w, 0)]), so non-negativity fits signed weights; a synergy is its + half
  minus its - half. Curve: variance accounted for, VAF = 1 - |V - WH|^2 / |V|^2 (uncentred,
  as usual for synergies), for k = 1..n. k is the parallel-analysis k unless given.

Synergy rows are direction-normalised: scaled so their largest |entry| is 1 with that entry
positive, then clipped into (-0.999, 0.999). Rows are ordered by the variance they explain.
Each pattern's reconstruction error is measured the way the learner drives the synergies:
c = least-squares projection of w onto the rows, clipped to (-1, 1); w_hat = clip(S^T c).
"""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from .action import Action, Stage
from .config import LearnerConfig
from .store import SARStore, atomic_write_json

FORMAT = "cosim-synergies"
VERSION = 1
W_MAX = 0.999  # decoded motor weights are clipped to (-W_MAX, W_MAX)
C_MAX = 1.0 - 1e-6  # synergy activations are clipped into the open interval (-1, 1)
METHODS = ("fa", "nmf")


# --- data ---------------------------------------------------------------------------------------
def coactivation_patterns(store: SARStore) -> tuple[np.ndarray, list[dict[str, int]]]:
    """(rows, index): the weights of both (all) stages of every stored action, one row each."""
    rows, index = [], []
    for sar in store:
        for i, st in enumerate(sar.action.stages):
            rows.append(np.asarray(st.weights, dtype=float))
            index.append({"sar_id": int(sar.id), "stage": i})
    if not rows:
        raise ValueError("the store holds no actions")
    return np.vstack(rows), index


def _varying(X: np.ndarray) -> np.ndarray:
    return np.std(X, axis=0) > 1e-12


def _standardise(X: np.ndarray) -> np.ndarray:
    sd = X.std(axis=0)
    return (X - X.mean(axis=0)) / sd


# --- the criterion ------------------------------------------------------------------------------
def parallel_analysis(X: np.ndarray, n_iter: int = 200, percentile: float = 95.0, seed: int = 0) -> dict[str, Any]:
    """Horn's parallel analysis on the correlation matrix of X's varying columns (module docstring)."""
    X = np.asarray(X, dtype=float)
    Z = _standardise(X[:, _varying(X)])
    m, p = Z.shape
    if p == 0 or m < 2:
        return {"name": "parallel_analysis", "percentile": percentile, "n_iter": n_iter, "seed": seed,
                "eigenvalues": [], "threshold": [], "k": 0}
    eig = np.sort(np.linalg.eigvalsh(np.corrcoef(Z, rowvar=False).reshape(p, p)))[::-1]
    rng = np.random.default_rng(seed)
    null = np.empty((n_iter, p))
    for it in range(n_iter):
        Zs = rng.permuted(Z, axis=0)
        null[it] = np.sort(np.linalg.eigvalsh(np.corrcoef(Zs, rowvar=False).reshape(p, p)))[::-1]
    thr = np.percentile(null, percentile, axis=0)
    above = eig > thr
    k = int(np.argmin(above)) if not above.all() else p
    return {"name": "parallel_analysis", "percentile": percentile, "n_iter": n_iter, "seed": seed,
            "eigenvalues": eig.tolist(), "threshold": thr.tolist(), "k": k}


# --- the two factorisations ---------------------------------------------------------------------
def _fa(Z: np.ndarray, k: int, seed: int, rotation: str | None = "varimax") -> np.ndarray:
    from sklearn.decomposition import FactorAnalysis

    fa = FactorAnalysis(n_components=k, rotation=rotation, random_state=seed, max_iter=2000)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fa.fit(Z)
    return np.asarray(fa.components_, dtype=float)  # (k, p), standardised loadings


def _split(X: np.ndarray) -> np.ndarray:
    return np.hstack([np.maximum(X, 0.0), np.maximum(-X, 0.0)])


def _nmf(V: np.ndarray, k: int, seed: int, tol: float = 1e-5, max_iter: int = 3000) -> tuple[np.ndarray, np.ndarray]:
    from sklearn.decomposition import NMF

    model = NMF(n_components=k, init="nndsvda", random_state=seed, max_iter=max_iter, tol=tol)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        W = model.fit_transform(V)
    return W, np.asarray(model.components_, dtype=float)


def _vaf(V: np.ndarray, W: np.ndarray, H: np.ndarray) -> float:
    tot = float(np.sum(V**2))
    return 1.0 - float(np.sum((V - W @ H) ** 2)) / tot if tot > 0 else 1.0


def fa_curve(X: np.ndarray, k_max: int | None = None, seed: int = 0) -> list[float]:
    """Share of standardised variance explained by k common factors, k = 1..k_max (default n)."""
    Z = _standardise(X[:, _varying(X)])
    p = Z.shape[1]
    k_max = p if k_max is None else min(k_max, p)
    return [float(np.sum(_fa(Z, k, seed, rotation=None) ** 2) / p) for k in range(1, k_max + 1)]


def nmf_curve(X: np.ndarray, k_max: int | None = None, seed: int = 0) -> list[float]:
    """VAF of NMF with k synergies on the +/- split patterns, k = 1..k_max (default n)."""
    V = _split(X)
    k_max = X.shape[1] if k_max is None else min(k_max, X.shape[1])
    out = []
    for k in range(1, k_max + 1):  # looser fits than the final one: the VAF agrees to ~1e-3, 4x faster
        W, H = _nmf(V, k, seed, tol=1e-3, max_iter=500)
        out.append(_vaf(V, W, H))
    return out


def normalise_rows(S: np.ndarray) -> np.ndarray:
    """Each row / its largest |entry| with that entry made positive, clipped into (-W_MAX, W_MAX)."""
    S = np.array(S, dtype=float)
    for r in S:
        j = int(np.argmax(np.abs(r)))
        if abs(r[j]) > 0:
            r /= r[j]
    return np.clip(S, -W_MAX, W_MAX)


def fit_fa(X: np.ndarray, k: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(k x n synergies in motor units, un-normalised; share of standardised variance of each)."""
    keep = _varying(X)
    Z = _standardise(X[:, keep])
    k = min(k, Z.shape[1])
    L = _fa(Z, k, seed)
    share = np.sum(L**2, axis=1) / Z.shape[1]
    S = np.zeros((k, X.shape[1]))
    S[:, keep] = L * X[:, keep].std(axis=0)
    order = np.argsort(-share, kind="stable")
    return S[order], share[order]


def fit_nmf(X: np.ndarray, k: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(k x n signed synergies, share of |V|^2 each accounts for on its own)."""
    n = X.shape[1]
    k = min(k, n)
    V = _split(X)
    W, H = _nmf(V, k, seed)
    tot = float(np.sum(V**2)) or 1.0
    share = np.array([np.sum(np.outer(W[:, j], H[j]) ** 2) / tot for j in range(k)])
    S = H[:, :n] - H[:, n:]
    order = np.argsort(-share, kind="stable")
    return S[order], share[order]


# --- the basis the learner drives ---------------------------------------------------------------
class SynergyBasis:
    """k fixed synergies over n motors: w = clip(S^T c, -W_MAX, W_MAX), c in (-1, 1)^k."""

    def __init__(self, synergies: Any, muscles: Sequence[str] | None = None) -> None:
        S = np.array(synergies, dtype=float)
        if S.ndim != 2 or S.shape[0] < 1 or S.shape[1] < 1 or not np.all(np.isfinite(S)):
            raise ValueError(f"synergies must be a finite k x n matrix (got shape {S.shape})")
        if muscles is not None and len(muscles) != S.shape[1]:
            raise ValueError(f"{len(muscles)} muscle names for {S.shape[1]} motors")
        S.setflags(write=False)
        self.S = S
        self.muscles = list(muscles) if muscles is not None else [f"m{i}" for i in range(S.shape[1])]

    @property
    def k(self) -> int:
        return int(self.S.shape[0])

    @property
    def n_motors(self) -> int:
        return int(self.S.shape[1])

    def encode_weights(self, w: Any) -> np.ndarray:
        """Least-squares activations of motor weights (n,) or (m, n), clipped into (-1, 1)."""
        w = np.asarray(w, dtype=float)
        W = np.atleast_2d(w)
        if W.shape[1] != self.n_motors:
            raise ValueError(f"weights have {W.shape[1]} motors, the basis {self.n_motors}")
        C = np.linalg.lstsq(self.S.T, W.T, rcond=None)[0].T
        C = np.clip(C, -C_MAX, C_MAX)
        return C[0] if w.ndim == 1 else C

    def decode_weights(self, c: Any) -> np.ndarray:
        """Motor weights clip(S^T c, -W_MAX, W_MAX) of activations (k,) or (m, k)."""
        c = np.asarray(c, dtype=float)
        if c.shape[-1] != self.k:
            raise ValueError(f"activations have {c.shape[-1]} entries, the basis {self.k}")
        return np.clip(c @ self.S, -W_MAX, W_MAX)

    def _map(self, action: Action, f, n_in: int, cfg: LearnerConfig | None) -> Action:
        if action.n_motors != n_in:
            raise ValueError(f"action has {action.n_motors} weights per stage, expected {n_in}")
        return Action(tuple(Stage.make(f(s.weights), s.duration, s.gain, s.levels, s.times, cfg) for s in action.stages))

    def encode(self, action: Action, cfg: LearnerConfig | None = None) -> Action:
        """The reduced action: each stage's weights replaced by its k synergy activations."""
        return self._map(action, self.encode_weights, self.n_motors, cfg)

    def decode(self, reduced: Action, cfg: LearnerConfig | None = None) -> Action:
        """The motor action of a reduced one; duration, gain and waypoints are unchanged."""
        return self._map(reduced, self.decode_weights, self.k, cfg)

    def reconstruction_errors(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """Per pattern: RMS error over motors, relative error |x - x_hat| / |x|; overall VAF."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        R = X - self.decode_weights(self.encode_weights(X))
        err = np.linalg.norm(R, axis=1)
        norm = np.linalg.norm(X, axis=1)
        rel = np.where(norm > 0, err / np.where(norm > 0, norm, 1.0), 0.0)
        tot = float(np.sum(X**2))
        vaf = 1.0 - float(np.sum(R**2)) / tot if tot > 0 else 1.0
        return err / np.sqrt(X.shape[1]), rel, vaf

    def to_dict(self) -> dict[str, Any]:
        return {"k": self.k, "muscles": list(self.muscles), "synergies": self.S.tolist()}

    @classmethod
    def identity(cls, n: int, muscles: Sequence[str] | None = None) -> "SynergyBasis":
        return cls(np.eye(n), muscles)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "SynergyBasis":
        return cls(d["synergies"], d.get("muscles"))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> "SynergyBasis":
        """Read a synergy file written by `save_synergies` (or any dict with a `synergies` matrix)."""
        with open(path, encoding="utf-8") as f:
            d = json.load(f)
        if not isinstance(d, dict) or "synergies" not in d:
            raise ValueError(f"{path}: not a synergy file (no 'synergies' matrix)")
        return cls.from_dict(d)


# --- the whole analysis -------------------------------------------------------------------------
@dataclass
class SynergyAnalysis:
    method: str
    k: int
    muscles: list[str]
    synergies: np.ndarray  # (k, n), direction-normalised, in (-1, 1)
    variance_explained: list[float]  # per synergy, in the method's own measure
    criterion: dict[str, Any]
    curve: dict[str, Any]
    patterns: list[dict[str, Any]]  # per pattern: sar_id, stage, rmse, relative
    reconstruction_vaf: float
    n_patterns: int

    @property
    def basis(self) -> SynergyBasis:
        return SynergyBasis(self.synergies, self.muscles)

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "method": self.method,
            "k": self.k,
            "muscles": list(self.muscles),
            "synergies": np.asarray(self.synergies).tolist(),
            "variance_explained": [float(x) for x in self.variance_explained],
            "variance_explained_total": float(np.sum(self.variance_explained)),
            "criterion": self.criterion,
            "curve": self.curve,
            "n_patterns": self.n_patterns,
            "reconstruction": {"vaf": self.reconstruction_vaf, "patterns": self.patterns},
        }


def analyse_patterns(
    X: Any,
    method: str = "fa",
    muscles: Sequence[str] | None = None,
    k: int | None = None,
    seed: int = 0,
    n_iter: int = 200,
    percentile: float = 95.0,
    k_max_curve: int | None = None,
    index: list[dict[str, int]] | None = None,
) -> SynergyAnalysis:
    """Synergies of patterns X (rows = patterns, columns = motors); k by parallel analysis unless given."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[0] < 2 or not np.all(np.isfinite(X)):
        raise ValueError("need a finite 2-D array of at least 2 patterns")
    n = X.shape[1]
    muscles = list(muscles) if muscles is not None else [f"m{i}" for i in range(n)]
    if len(muscles) != n:
        raise ValueError(f"{len(muscles)} muscle names for {n} motors")
    crit = parallel_analysis(X, n_iter=n_iter, percentile=percentile, seed=seed)
    k_used = max(1, crit["k"]) if k is None else int(k)
    crit = dict(crit, k_used=k_used, k_given=k is not None)
    n_var = int(np.sum(_varying(X)))
    if method == "fa":
        if n_var == 0:
            raise ValueError("no motor varies across the patterns: nothing to factor")
        k_used = min(k_used, n_var)
        S, share = fit_fa(X, k_used, seed)
        curve = {"name": "fa_common_variance_share", "k": list(range(1, min(k_max_curve or n_var, n_var) + 1)),
                 "value": fa_curve(X, k_max_curve, seed)}
    else:
        S, share = fit_nmf(X, k_used, seed)
        curve = {"name": "nmf_vaf", "k": list(range(1, min(k_max_curve or n, n) + 1)), "value": nmf_curve(X, k_max_curve, seed)}
    crit["k_used"] = int(S.shape[0])
    S = normalise_rows(S)
    basis = SynergyBasis(S, muscles)
    rmse, rel, vaf = basis.reconstruction_errors(X)
    index = index or [{"row": i} for i in range(X.shape[0])]
    pats = [dict(ix, rmse=float(a), relative=float(b)) for ix, a, b in zip(index, rmse, rel)]
    return SynergyAnalysis(method, int(S.shape[0]), muscles, S, [float(x) for x in share], crit, curve, pats, vaf, int(X.shape[0]))


def analyse_store(store: SARStore, method: str = "fa", muscles: Sequence[str] | None = None, **kw: Any) -> SynergyAnalysis:
    """`analyse_patterns` on the co-activation patterns of every stage of every stored action."""
    X, index = coactivation_patterns(store)
    return analyse_patterns(X, method, muscles, index=index, **kw)


def save_synergies(analysis: SynergyAnalysis, path: str | os.PathLike[str]) -> None:
    atomic_write_json(path, analysis.to_dict())


def best_match(true: np.ndarray, found: np.ndarray) -> np.ndarray:
    """For each true synergy (row), the largest |cosine similarity| with any found row."""
    A = np.asarray(true, float)
    B = np.asarray(found, float)
    A = A / np.linalg.norm(A, axis=1, keepdims=True)
    nb = np.linalg.norm(B, axis=1, keepdims=True)
    B = B / np.where(nb > 0, nb, 1.0)
    return np.max(np.abs(A @ B.T), axis=1)
