#!/usr/bin/python3
"""Plain numpy reference of cvarl's CVA identification (docs/sysid.md), for
the speed ratios in bench/sysid and as an independent check of the printed
results. Both methods of src/sysid/cva.cc, written the way numpy invites:
the windows are stacked into an explicit N x 2L(m+q) matrix
(sliding_window_view, copied contiguous) and S = Z^T Z / N; numpy.linalg for Cholesky, solves,
SVD and eigenvalues; each candidate's one-step predictor is a Python loop
over the samples.

  --method arx (default, IdentifyMethod::kArx): the ARX lag by AIC on the
      windows of the largest lag, CVA at that lag, every order scored by its
      own one-step predictor. Prints the same table as `cvarl identify`
      (header, lag table, order table, chosen line), so the two can be
      compared with diff.
  --method scan (IdentifyMethod::kScan): every (l, n) on the windows of
      --max-lag (default 10), the regression log|R|, the lag-price rule.

  /usr/bin/python3 bench/sysid/numpy_cva.py --data dryer.csv --inputs u_voltage --outputs y_air_temp
  OPENBLAS_NUM_THREADS=1 /usr/bin/python3 bench/sysid/numpy_cva.py --method scan --bench 10000 100000
"""
import argparse
import csv
import sys
import time

import numpy as np

AUTOMATIC_LAG_CAP = 40  # the largest automatic max lag
ORDER_CAP = 30          # the default largest order


class InputError(Exception):
    pass


# ---- data, scaling and the window covariance --------------------------------

def channel_scaling(episodes):
    """Mean and standard deviation of every channel over all rows (step 1)."""
    allw = np.vstack(episodes)
    if allw.shape[0] < 2:
        raise InputError("too few rows: %d" % allw.shape[0])
    mean, scale = allw.mean(0), allw.std(0)
    for c in range(allw.shape[1]):
        if not scale[c] > 1e-12 * abs(mean[c]) or scale[c] == 0:
            raise InputError("channel %d is constant (value %g)" % (c, mean[c]))
    return mean, scale


def count_windows(episodes, lag):
    return sum(max(0, len(w) - 2 * lag + 1) for w in episodes)


def automatic_max_lag(episodes, d):
    """The largest lag <= 40 with at least 2 (2 L d) + 1 windows."""
    lag = 0
    while lag < AUTOMATIC_LAG_CAP and count_windows(episodes, lag + 1) >= 4 * (lag + 1) * d + 1:
        lag += 1
    return lag


def window_covariance(episodes, mean, scale, lag, ridge):
    """S = (1/N) sum z z^T + ridge I over every window of 2 lag rows (step 2),
    z(t) = [w(t-lag); ..; w(t+lag-1)] of the scaled data; returns (S, N)."""
    k = 2 * lag
    d = episodes[0].shape[1]
    S = np.zeros((k * d, k * d))
    N = 0
    for w in episodes:
        t = w.shape[0]
        if t < k:
            continue
        # The stacked windows as one contiguous (t-k+1) x kd matrix: a strided
        # view of the overlapping rows would send z.T @ z to numpy's own loop
        # instead of BLAS (20x slower at N = 20000, L = 40, d = 8).
        z = np.lib.stride_tricks.sliding_window_view((w - mean) / scale, (k, d))[:, 0]
        z = np.ascontiguousarray(z.reshape(t - k + 1, k * d))
        S += z.T @ z
        N += t - k + 1
    return S / N + ridge * np.eye(k * d), N


class Layout:
    """Positions inside the window of lag L: sample t + s, channel c at (s + L) d + c."""

    def __init__(self, L, m, q):
        self.L, self.m, self.q, self.d = L, m, q, m + q

    def at(self, s, c):
        return (s + self.L) * self.d + c

    def past(self, l, s0=0):
        """[u(t+s0-1) .. u(t+s0-l), y(t+s0-1) .. y(t+s0-l)]"""
        return [self.at(s0 - i, c) for i in range(1, l + 1) for c in range(self.m)] + \
               [self.at(s0 - i, self.m + c) for i in range(1, l + 1) for c in range(self.q)]

    def future(self, l, first, count):
        return [self.at(i, first + c) for i in range(l) for c in range(count)]


# ---- criteria -----------------------------------------------------------------

def corrected_aic(log_det, params, q, N):
    """N log|R| + 2 f params, f = N / (N - (params/q + (q+1)/2)) (Larimore)."""
    denom = N - (params / q + (q + 1) / 2.0)
    if denom <= 0 or not np.isfinite(log_det):
        return np.inf
    return N * log_det + 2.0 * (N / denom) * params


def aic_value(log_det, n, m, q, N):
    return corrected_aic(log_det, n * (2 * q + m) + q * m + q * (q + 1) / 2.0, q, N)


def log_det_spd(a):
    try:
        return 2.0 * np.log(np.diag(np.linalg.cholesky(a))).sum()
    except np.linalg.LinAlgError:
        return -np.inf


def spectral_radius(a):
    return max(abs(np.linalg.eigvals(a))) if a.size else 0.0


# ---- CVA at one lag and the models of every order -------------------------------

def fit_lag(S, lay, l, max_order):
    """Steps 3-7 at lag l: canonical correlations, the state map J of the
    largest order, and the covariance of [u(t); x(t); x(t+1); y(t)]."""
    m, q = lay.m, lay.q
    ix = np.ix_
    P, P1 = lay.past(l, 0), lay.past(l, 1)
    UF, F = lay.future(l, 0, m), lay.future(l, m, q)
    Ut, Yt = lay.future(1, 0, m), lay.future(1, m, q)
    Spp, Sff, Sfp = S[ix(P, P)], S[ix(F, F)], S[ix(F, P)]
    if m > 0:
        Lu = np.linalg.cholesky(S[ix(UF, UF)])
        Wp = np.linalg.solve(Lu, S[ix(UF, P)])
        Wf = np.linalg.solve(Lu, S[ix(UF, F)])
        Spp, Sff, Sfp = Spp - Wp.T @ Wp, Sff - Wf.T @ Wf, Sfp - Wf.T @ Wp
    Lp, Lf = np.linalg.cholesky(Spp), np.linalg.cholesky(Sff)
    H = np.linalg.solve(Lp, np.linalg.solve(Lf, Sfp).T).T
    _, sv, vt = np.linalg.svd(H, full_matrices=False)
    rank = min(H.shape)
    cap = min(rank, ORDER_CAP) if max_order < 0 else min(rank, max_order)
    J = np.linalg.solve(Lp.T, vt[:cap].T).T
    Z = Ut + P + P1 + Yt
    np_ = len(P)
    T = np.zeros((m + 2 * cap + q, m + 2 * np_ + q))
    T[:m, :m] = np.eye(m)
    T[m:m + cap, m:m + np_] = J
    T[m + cap:m + 2 * cap, m + np_:m + 2 * np_] = J
    T[m + 2 * cap:, m + 2 * np_:] = np.eye(q)
    return {"l": l, "cap": cap, "big": T @ S[ix(Z, Z)] @ T.T, "J": J, "sv": sv}


def build(fit, m, q, n):
    """A, B, C, D, K, R of order n by regression on the covariances (step 7)."""
    big, cap = fit["big"], fit["cap"]
    x, u = list(range(m, m + n)), list(range(m))
    x1, y = list(range(m + cap, m + cap + n)), list(range(m + 2 * cap, m + 2 * cap + q))
    Z, Y = x + u, x1 + y
    Szz, Syz, Syy = big[np.ix_(Z, Z)], big[np.ix_(Y, Z)], big[np.ix_(Y, Y)]
    theta = np.linalg.solve(Szz, Syz.T).T
    resid = Syy - theta @ Syz.T
    R = resid[n:, n:]
    K = np.linalg.solve(R, resid[:n, n:].T).T
    return {"A": theta[:n, :n], "B": theta[:n, n:], "C": theta[n:, :n], "D": theta[n:, n:],
            "K": K, "R": R, "state_map": fit["J"][:n]}


def unscale(model, mean, scale, m, q, l):
    """Back to data units (step 1)."""
    su, sy = scale[:m], scale[m:]
    model["u_mean"], model["y_mean"] = mean[:m], mean[m:]
    model["B"] = model["B"] / su
    model["C"] = sy[:, None] * model["C"]
    model["D"] = sy[:, None] * model["D"] / su
    model["K"] = model["K"] / sy
    model["R"] = sy[:, None] * model["R"] * sy
    model["state_map"] = model["state_map"] / np.concatenate([np.tile(su, l), np.tile(sy, l)])
    return model


def own_innovations(model, episodes, m, l):
    """The candidate's one-step predictor over the data (step 8): x(l) from
    the window, then x <- (A - K C) x + (B - K D) du + K dy; returns the mean
    of e e^T over t >= l and the count."""
    A, B, C, D, K = model["A"], model["B"], model["C"], model["D"], model["K"]
    Ap, Bp = A - K @ C, B - K @ D
    q = C.shape[0]
    total, count = np.zeros((q, q)), 0
    for w in episodes:
        T = w.shape[0]
        if T <= l:
            continue
        du, dy = w[:, :m] - model["u_mean"], w[:, m:] - model["y_mean"]
        past = np.concatenate([du[l - 1::-1].ravel(), dy[l - 1::-1].ravel()])
        x = model["state_map"] @ past
        drive = dy[l:] @ K.T + du[l:] @ Bp.T
        X = np.empty((T - l, len(x)))
        for t in range(T - l):
            X[t] = x
            x = Ap @ x + drive[t]
        E = dy[l:] - X @ C.T - du[l:] @ D.T
        total += E.T @ E
        count += T - l
    return (total / count if count else total), count


def finite(model):
    return all(np.all(np.isfinite(v)) for v in model.values())


# ---- the default method: ARX lag, then the order by the own predictor ----------

def arx_lags(S, lay, N, min_lag, log_scale):
    """AIC of y(t) = D0 u(t) + sum_{i<=p} G_i w(t-i) for p = min_lag .. L from
    one Cholesky of cov([u(t); w(t-1); ..; w(t-L)]) (step 11)."""
    m, q, d, L = lay.m, lay.q, lay.d, lay.L
    Z = lay.future(1, 0, m) + [lay.at(-i, c) for i in range(1, L + 1) for c in range(d)]
    Yt = lay.future(1, m, q)
    Lz = np.linalg.cholesky(S[np.ix_(Z, Z)])
    G = np.linalg.solve(Lz, S[np.ix_(Z, Yt)])
    Syy = S[np.ix_(Yt, Yt)]
    out = []
    for p in range(min_lag, L + 1):
        Gp = G[:m + p * d]
        ld = log_det_spd(Syy - Gp.T @ Gp) + log_scale
        out.append((p, ld, corrected_aic(ld, q * (m + p * d) + q * (q + 1) / 2.0, q, N)))
    return out


def identify_arx(episodes, m, q, min_lag=1, max_lag=-1, max_order=-1, ridge=1e-8):
    d = m + q
    mean, scale = channel_scaling(episodes)
    L = max_lag if max_lag > 0 else max(1, automatic_max_lag(episodes, d))
    windows = count_windows(episodes, L)
    if windows < 4 * L * d + 1:
        raise InputError("too few samples for max lag %d: %d windows" % (L, windows))
    log_scale = 2 * np.log(scale[m:]).sum()
    S, N = window_covariance(episodes, mean, scale, L, ridge)
    lags = arx_lags(S, Layout(L, m, q), N, min_lag, log_scale)
    l, best = min_lag, np.inf
    for p, _, aic in lags:
        if aic < best:
            l, best = p, aic
    if not np.isfinite(best):
        raise InputError("no history length has a finite AIC")
    S, _ = window_covariance(episodes, mean, scale, l, ridge)
    fit = fit_lag(S, Layout(l, m, q), l, max_order)
    cands, models, scored = [], [], 0
    for n in range(1, fit["cap"] + 1):
        c = unscale(build(fit, m, q, n), mean, scale, m, q, l)
        ld = aic = rho = rho_p = np.inf
        if finite(c):
            rho, rho_p = spectral_radius(c["A"]), spectral_radius(c["A"] - c["K"] @ c["C"])
            if rho_p < 1:
                R, scored = own_innovations(c, episodes, m, l)
                R = R + np.diag(ridge * scale[m:] ** 2)
                ld = log_det_spd(R)
                aic = aic_value(ld, n, m, q, scored)
        cands.append({"l": l, "n": n, "ld": ld, "aic": aic, "rho": rho, "rho_p": rho_p,
                      "stable": rho < 1 and rho_p < 1})
        models.append(c)

    def pick(stable_only):
        chosen, low = -1, np.inf
        for i, c in enumerate(cands):
            if np.isfinite(c["aic"]) and (c["stable"] or not stable_only) and c["aic"] < low:
                chosen, low = i, c["aic"]
        return chosen

    index = pick(True)
    if index < 0:
        index = pick(False)
    if index < 0:
        raise InputError("no candidate model has a finite AIC")
    chosen = cands[index]
    return {"lags": lags, "cands": cands, "chosen": chosen, "samples": scored, "max_lag": L,
            "max_order": fit["cap"], "lag_at_cap": l == L and L > min_lag,
            "order_at_cap": chosen["n"] == fit["cap"] and fit["cap"] > 1}


def print_arx_table(name, m, q, r):
    """The layout of `cvarl identify` (apps/cvarl/identify_cmd.cc)."""
    cap = lambda at: "  (at the cap: a larger bound may choose more)" if at else ""
    c = r["chosen"]
    out = ["# %s: %d inputs, %d outputs, N = %d samples" % (name, m, q, r["samples"]),
           "# history length: ARX model of the past, l = %d .. %d" % (r["lags"][0][0], r["max_lag"]),
           "%4s %12s %14s" % ("l", "log|R|", "AIC")]
    for p, ld, aic in r["lags"]:
        note = "  <- chosen" + cap(r["lag_at_cap"]) if p == c["l"] else ""
        out.append("%4d %12.4f %14.2f%s" % (p, ld, aic, note))
    out.append("# order at l = %d: n = 1 .. %d" % (c["l"], r["max_order"]))
    out.append("%4s %4s %12s %14s" % ("l", "n", "log|R|", "AIC"))
    for k in r["cands"]:
        note = "<- chosen" + cap(r["order_at_cap"]) if k is c else ("" if k["stable"] else "unstable")
        out.append("%4d %4d %12.4f %14.2f" % (k["l"], k["n"], k["ld"], k["aic"]) +
                   ("  " + note if note else ""))
    out.append("chosen: l = %d%s, n = %d%s, log|R| = %.4f, AIC = %.2f; spectral radius of A %.4f, "
               "of A-KC %.4f%s" % (c["l"], " (cap)" if r["lag_at_cap"] else "", c["n"],
                                   " (cap)" if r["order_at_cap"] else "", c["ld"], c["aic"],
                                   c["rho"], c["rho_p"],
                                   "" if c["stable"] else " (UNSTABLE: no stable candidate)"))
    print("\n".join(out))


# ---- the scan method: every (l, n) on the windows of max lag ---------------------

def identify_scan(episodes, m, q, max_lag=10, min_lag=1, max_order=-1, ridge=1e-8, lag_price=1.0):
    d = m + q
    mean, scale = channel_scaling(episodes)
    L = max_lag
    S, N = window_covariance(episodes, mean, scale, L, ridge)
    log_scale = 2 * np.log(scale[m:]).sum()
    lay = Layout(L, m, q)
    cands = []
    for l in range(min_lag, L + 1):
        fit = fit_lag(S, lay, l, max_order)
        for n in range(1, fit["cap"] + 1):
            c = build(fit, m, q, n)
            ld = np.linalg.slogdet(c["R"])[1] + log_scale
            aic = aic_value(ld, n, m, q, N)
            stable = spectral_radius(c["A"]) < 1 and spectral_radius(c["A"] - c["K"] @ c["C"]) < 1
            cands.append((l, n, ld, aic, stable))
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


# ---- data and the command line --------------------------------------------------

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


def read_episodes(path, inputs, outputs, episode_column):
    """The named columns of a CSV with a header row, split into episodes where
    the episode column changes value."""
    with open(path) as f:
        rows = list(csv.reader(f))
    head = [h.strip() for h in rows[0]]
    data = np.array([r for r in rows[1:] if r], dtype=float)
    for c in inputs + outputs + ([episode_column] if episode_column else []):
        if c not in head:
            raise InputError("%s: no column '%s'" % (path, c))
    w = data[:, [head.index(c) for c in inputs + outputs]]
    if not episode_column:
        return [w]
    e = data[:, head.index(episode_column)]
    starts = [0] + [i for i in range(1, len(e)) if e[i] != e[i - 1]] + [len(e)]
    return [w[a:b] for a, b in zip(starts, starts[1:])]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--method", choices=["arx", "scan"], default="arx")
    ap.add_argument("--data", "--csv", dest="data", help="CSV file with a header row")
    ap.add_argument("--inputs", default="")
    ap.add_argument("--outputs", default="")
    ap.add_argument("--episode-column", default="")
    ap.add_argument("--min-lag", type=int, default=1)
    ap.add_argument("--max-lag", type=int, default=None,
                    help="arx: default automatic (at most 40); scan: default 10")
    ap.add_argument("--max-order", type=int, default=-1)
    ap.add_argument("--ridge", type=float, default=1e-8)
    ap.add_argument("--bench", type=int, nargs="*",
                    help="CPU time on a random 2-input, 11-output record of each length")
    a = ap.parse_args()
    if a.data:
        ins = [s for s in a.inputs.split(",") if s]
        outs = [s for s in a.outputs.split(",") if s]
        try:
            episodes = read_episodes(a.data, ins, outs, a.episode_column)
            if a.method == "arx":
                r = identify_arx(episodes, len(ins), len(outs), a.min_lag,
                                 a.max_lag if a.max_lag is not None else -1, a.max_order, a.ridge)
                print_arx_table(a.data, len(ins), len(outs), r)
            else:
                l, n, aic, N, cands = identify_scan(episodes, len(ins), len(outs),
                                                    a.max_lag or 10, a.min_lag, a.max_order,
                                                    a.ridge)
                for c in cands:
                    print("%4d %4d %12.4f %14.2f" % c[:4])
                print("chosen l=%d n=%d aic=%.2f N=%d" % (l, n, aic, N))
        except (InputError, OSError, ValueError) as e:
            print("numpy_cva: error: %s" % e, file=sys.stderr)
            return 2
    for rows in a.bench or []:
        w = random_data(rows)
        t0 = time.process_time()
        if a.method == "arx":
            r = identify_arx([w], 2, 11, max_lag=a.max_lag or -1)
            l, n = r["chosen"]["l"], r["chosen"]["n"]
        else:
            l, n, _, _, _ = identify_scan([w], 2, 11, max_lag=a.max_lag or 10)
        dt = time.process_time() - t0
        print("numpy %s N=%d: %.3f s CPU (l=%d n=%d)" % (a.method, rows, dt, l, n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
