"""Reference timings for `dispmix bench pbe`: scipy's LSODA and VODE (Adams) on the same equations.

Reads a JSON problem on standard input (n0, rates, the nonzero kernel entries, t_eval, rtol, atol,
repeat, budget) and prints a JSON report (median wall time and mean CPU time per run). The
right-hand side is a sparse matrix-vector product, the fastest way to state eqs. 12-13 in scipy,
so the comparison is with scipy at its best.

Timing rule, the same as for dispmix's own solvers in `dispmix bench pbe`: one untimed warm-up
run, then runs until at least `repeat` of them and at least `budget` seconds, the median wall
time of those runs and their mean CPU time.
"""

import json
import sys
import time

import numpy as np
import scipy
from scipy.integrate import ode, solve_ivp
from scipy.sparse import csr_matrix


def main():
    d = json.load(sys.stdin)
    n0 = np.asarray(d["n0"], dtype=float)
    rates = np.asarray(d["rates"], dtype=float)
    P = n0.size
    p, q, beta = (np.asarray(d[k]) for k in ("p", "q", "beta"))
    rows = np.concatenate([p - 1, np.arange(P)])
    cols = np.concatenate([q - 1, np.arange(P)])
    vals = np.concatenate([beta * rates[q - 1], -rates])
    A = csr_matrix((vals, (rows, cols)), shape=(P, P))
    t_eval = np.asarray(d["t_eval"], dtype=float)
    rtol, atol, repeat = d["rtol"], d["atol"], int(d["repeat"])
    budget = float(d.get("budget", 0.0))
    calls = [0]

    def fun(t, y):
        calls[0] += 1
        return A @ y

    def lsoda():
        sol = solve_ivp(fun, (0.0, t_eval[-1]), n0, method="LSODA", t_eval=t_eval, rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(sol.message)
        return sol.y[:, -1]

    def vode_adams():
        r = ode(fun).set_integrator("vode", method="adams", rtol=rtol, atol=atol, nsteps=10**8)
        r.set_initial_value(n0, 0.0)
        y = n0
        for t in t_eval[1:]:
            y = r.integrate(t)
            if not r.successful():
                raise RuntimeError(f"vode failed at t = {t}")
        return y

    report = {"scipy": scipy.__version__, "numpy": np.__version__}
    for name, solver in (("lsoda", lsoda), ("vode_adams", vode_adams)):
        solver()  # warm-up, untimed
        times = []
        cpu_start = time.process_time()
        started = time.perf_counter()
        while len(times) < repeat or time.perf_counter() - started < budget:
            calls[0] = 0
            start = time.perf_counter()
            y = solver()
            times.append(time.perf_counter() - start)
        cpu = (time.process_time() - cpu_start) / len(times)
        report[name] = {
            "seconds": sorted(times)[len(times) // 2],
            "cpu_seconds": cpu,
            "nfev": calls[0],
            "runs": len(times),
            "y_final": y.tolist(),
        }
    json.dump(report, sys.stdout)


if __name__ == "__main__":
    main()
