#!/usr/bin/python3
"""Plain numpy reference of cvarl's CVA scan (docs/sysid.md), for the speed
ratio in bench/. Same method and rules as src/sysid/cva.cc, written the way
numpy invites: the windows are stacked into an explicit N x 2L(m+q) matrix
(sliding_window_view) and S = Z^T Z / N; numpy.linalg for Cholesky, solves,
SVD and eigenvalues.

  OPENBLAS_NUM_THREADS=1 /usr/bin/python3 bench/sysid/numpy_cva.py --bench 10000 100000
  /usr/bin/python3 bench/sysid/numpy_cva.py --csv dryer.csv --inputs u_voltage --outputs y_air_temp
"""
import argparse
import csv
import time

import numpy as np


def window_covariance(w, lag):
    """w: T x d scaled data of one episode -> (sum of z z^T, windows)."""
    k = 2 * lag
    t, d = w.shape
    if t < k:
        return np.zeros((k * d, k * d)), 0
    z = np.lib.stride_tricks.sliding_window_view(w, (k, d))[:, 0].reshape(t - k + 1, k * d)
    return z.T @ z, t - k + 1


def aic_value(log_det, n, m, q, N):
    params = n * (2 * q + m) + q * m + q * (q + 1) / 2.0
    denom = N - (params / q + (q + 1) / 2.0)
    if denom <= 0:
        return np.inf
    return N * log_det + 2.0 * (N / denom) * params


def identify(episodes, m, q, max_lag=10, min_lag=1, max_order=-1, ridge=1e-8, lag_price=1.0):
    allw = np.vstack(episodes)
    mean, scale = allw.mean(0), allw.std(0)
    d = m + q
    L = max_lag
    S = np.zeros((2 * L * d, 2 * L * d))
    N = 0
    for w in episodes:
        s, n = window_covariance((w - mean) / scale, L)
        S += s
        N += n
    S = S / N + ridge * np.eye(S.shape[0])
    log_scale = 2 * np.log(scale[m:]).sum()
    at = lambda s, c: (s + L) * d + c
    cands, fits = [], {}
    for l in range(min_lag, L + 1):
        P = [at(-i, c) for i in range(1, l + 1) for c in range(m)] + \
            [at(-i, m + c) for i in range(1, l + 1) for c in range(q)]
        P1 = [at(1 - i, c) for i in range(1, l + 1) for c in range(m)] + \
             [at(1 - i, m + c) for i in range(1, l + 1) for c in range(q)]
        UF = [at(i, c) for i in range(l) for c in range(m)]
        F = [at(i, m + c) for i in range(l) for c in range(q)]
        Ut, Yt = [at(0, c) for c in range(m)], [at(0, m + c) for c in range(q)]
        ix = np.ix_
        Spp, Sff, Sfp = S[ix(P, P)], S[ix(F, F)], S[ix(F, P)]
        Lu = np.linalg.cholesky(S[ix(UF, UF)])
        Wp = np.linalg.solve(Lu, S[ix(UF, P)])
        Wf = np.linalg.solve(Lu, S[ix(UF, F)])
        Spp, Sff, Sfp = Spp - Wp.T @ Wp, Sff - Wf.T @ Wf, Sfp - Wf.T @ Wp
        Lp, Lf = np.linalg.cholesky(Spp), np.linalg.cholesky(Sff)
        H = np.linalg.solve(Lp, np.linalg.solve(Lf, Sfp).T).T
        _, sv, vt = np.linalg.svd(H, full_matrices=False)
        rank = min(H.shape)
        cap = min(rank, 30) if max_order < 0 else min(rank, max_order)
        J = np.linalg.solve(Lp.T, vt[:cap].T).T
        Z = Ut + P + P1 + Yt
        np_ = len(P)
        T = np.zeros((m + 2 * cap + q, m + 2 * np_ + q))
        T[:m, :m] = np.eye(m)
        T[m:m + cap, m:m + np_] = J
        T[m + cap:m + 2 * cap, m + np_:m + 2 * np_] = J
        T[-q:, -q:] = np.eye(q)
        big = T @ S[ix(Z, Z)] @ T.T
        fits[l] = (cap, big, J)
        for n in range(1, cap + 1):
            A, B, C, D, K, R = build(big, cap, m, q, n)
            ld = np.linalg.slogdet(R)[1] + log_scale
            aic = aic_value(ld, n, m, q, N)
            rho = max(abs(np.linalg.eigvals(A)))
            rho_p = max(abs(np.linalg.eigvals(A - K @ C)))
            cands.append((l, n, ld, aic, rho < 1 and rho_p < 1))
    best = {}
    for l, n, ld, aic, stable in cands:
        if stable and np.isfinite(aic) and (l not in best or aic < best[l][0]):
            best[l] = (aic, n)
    lags = sorted(best)
    pick = lags[0]
    for l in lags[1:]:
        if best[l][0] < best[pick][0] - lag_price * 2 * best[l][1] * d:
            pick = l
        else:
            break
    return pick, best[pick][1], best[pick][0], N, cands


def build(big, cap, m, q, n):
    x = list(range(m, m + n))
    u = list(range(m))
    x1 = list(range(m + cap, m + cap + n))
    y = list(range(m + 2 * cap, m + 2 * cap + q))
    Z, Y = x + u, x1 + y
    Szz, Syz, Syy = big[np.ix_(Z, Z)], big[np.ix_(Y, Z)], big[np.ix_(Y, Y)]
    theta = np.linalg.solve(Szz, Syz.T).T
    resid = Syy - theta @ Syz.T
    R = resid[n:, n:]
    K = np.linalg.solve(R, resid[:n, n:].T).T
    return theta[:n, :n], theta[:n, n:], theta[n:, :n], theta[n:, n:], K, R


def random_data(rows, n=6, m=2, q=11, seed=77):
    rng = np.random.default_rng(seed)
    while True:
        A = rng.normal(size=(n, n))
        A *= 0.8 / max(abs(np.linalg.eigvals(A)))
        B, C, K = rng.normal(size=(n, m)), rng.normal(size=(q, n)), 0.1 * rng.normal(size=(n, q))
        if max(abs(np.linalg.eigvals(A - K @ C))) < 0.95:
            break
    u = rng.normal(size=(rows, m))
    e = 0.2 * rng.normal(size=(rows, q))
    x = np.zeros(n)
    y = np.empty((rows, q))
    for t in range(rows):
        y[t] = C @ x + e[t]
        x = A @ x + B @ u[t] + K @ e[t]
    return np.hstack([u, y])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", type=int, nargs="*")
    ap.add_argument("--csv")
    ap.add_argument("--inputs", default="")
    ap.add_argument("--outputs", default="")
    ap.add_argument("--max-lag", type=int, default=10)
    a = ap.parse_args()
    if a.csv:
        with open(a.csv) as f:
            rows = list(csv.reader(f))
        head = rows[0]
        data = np.array(rows[1:], dtype=float)
        ins, outs = [s for s in a.inputs.split(",") if s], a.outputs.split(",")
        w = data[:, [head.index(c) for c in ins + outs]]
        l, n, aic, N, cands = identify([w], len(ins), len(outs), max_lag=a.max_lag)
        for c in cands:
            print("%4d %4d %12.4f %14.2f" % c[:4])
        print("chosen l=%d n=%d aic=%.2f N=%d" % (l, n, aic, N))
    for rows in a.bench or []:
        w = random_data(rows)
        t0 = time.process_time()
        l, n, aic, N, _ = identify([w], 2, 11)
        dt = time.process_time() - t0
        print("numpy N=%d: %.3f s CPU (l=%d n=%d)" % (rows, dt, l, n))


if __name__ == "__main__":
    main()
