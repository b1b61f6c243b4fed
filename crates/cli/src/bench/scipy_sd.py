"""Reference timings for `dispmix bench sd`: LAPACK dpotrf (scipy.linalg.cholesky, OpenBLAS) on the
very matrices faer factorised.

Reads JSON on standard input: {"repeat": R, "matrices": [{"n": n, "matrix": path, "factor": path}]},
each file raw little-endian float64, n x n column-major (the matrix is symmetric; "factor" holds
faer's lower Cholesky factor). Prints JSON: per matrix the median time of scipy's factorisation,
the relative residual |L L^T - A| / |A| of scipy's factor, and the largest difference between the two
factors relative to the largest entry.
"""

import json
import sys
import time

import numpy as np
import scipy
import scipy.linalg


def main():
    d = json.load(sys.stdin)
    repeat = int(d["repeat"])
    out = {"scipy": scipy.__version__, "numpy": np.__version__, "results": []}
    try:
        cfg = np.show_config(mode="dicts")
        out["blas"] = cfg["Build Dependencies"]["blas"]["name"]
    except Exception:  # noqa: BLE001 - older numpy: the name is only informative
        out["blas"] = "unknown"
    for m in d["matrices"]:
        n = int(m["n"])
        a = np.fromfile(m["matrix"], dtype="<f8").reshape((n, n), order="F")
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            low = scipy.linalg.cholesky(a, lower=True, check_finite=False)
            times.append(time.perf_counter() - start)
        faer = np.tril(np.fromfile(m["factor"], dtype="<f8").reshape((n, n), order="F"))
        residual = np.linalg.norm(low @ low.T - a) / np.linalg.norm(a)
        diff = np.max(np.abs(low - faer)) / np.max(np.abs(low))
        out["results"].append(
            {"n": n, "seconds": sorted(times)[len(times) // 2], "residual": residual, "factor_difference": diff}
        )
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
