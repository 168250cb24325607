"""scipy's rotation interpolants on the keyframes of the g3motion benchmark comparison.

Run by ``cargo run --release -p g3motion-studies --bin compare -- docs/`` inside the virtual
environment it creates (``requirements.txt`` beside this file); not meant to be run by hand,
though it can be: ``python scipy_bench.py MANIFEST.json``.

The manifest (JSON, written by the harness) lists cases. Each case names

- ``keyframes``: a ``.npy`` array of shape (K, 12), columns ``t, x, y, z, w, dx, dy, dz, dw, wx,
  wy, wz``: time, unit quaternion (scalar LAST, scipy's order), its time derivative (same order)
  and the world-frame angular velocity; only ``t`` and the quaternion are used here;
- optionally ``eval``: ``{"uniform": file, "random": file}``, ``.npy`` arrays of evaluation times,
  with ``build_repeats`` and ``eval_repeats``: the build and the evaluations are timed with
  ``time.perf_counter``, the median (and min, max) of the repeats reported;
- optionally ``accuracy_times`` (``.npy``) and ``accuracy_out`` (``{"rotation_spline": file,
  "slerp": file}``): both interpolants are evaluated at those times and the quaternions written
  (scalar FIRST, shape (M, 4)) for the harness to compare with the exact motion.

Prints one JSON document on stdout: versions, environment and per case the timings in seconds.
"""

import json
import os
import platform
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

# Each timed sample runs the operation often enough to last at least this long (small sizes).
MIN_SAMPLE_SECONDS = 0.02


def timed(fn, repeats):
    """Median, min and max seconds per call over ``repeats`` samples (one untimed warm-up call).

    A sample calls ``fn`` ``inner`` times, ``inner`` chosen from the warm-up so that a sample lasts
    at least MIN_SAMPLE_SECONDS; results are kept until the sample's clock has stopped, so that
    freeing them is not timed (as in the Rust harness).
    """
    t0 = time.perf_counter()
    keep = fn()
    first = time.perf_counter() - t0
    del keep
    inner = max(1, int(MIN_SAMPLE_SECONDS / max(first, 1e-9)) + 1) if first < MIN_SAMPLE_SECONDS else 1
    samples = []
    for _ in range(repeats):
        kept = []
        t0 = time.perf_counter()
        for _ in range(inner):
            kept.append(fn())
        dt = time.perf_counter() - t0
        del kept
        samples.append(dt / inner)
    return {
        "median": statistics.median(samples),
        "min": min(samples),
        "max": max(samples),
        "repeats": repeats,
        "inner": inner,
    }


def to_scalar_first(rot):
    q = rot.as_quat()  # scalar last, x y z w
    return np.ascontiguousarray(np.concatenate([q[:, 3:4], q[:, 0:3]], axis=1))


def run_case(case, base):
    kf = np.load(os.path.join(base, case["keyframes"]))
    times = np.ascontiguousarray(kf[:, 0])
    quat = np.ascontiguousarray(kf[:, 1:5])  # x y z w
    out = {"name": case["name"], "keyframes": int(kf.shape[0])}
    rot = Rotation.from_quat(quat)
    spline = RotationSpline(times, rot)
    slerp = Slerp(times, rot)
    if "eval" in case:
        br, er = case["build_repeats"], case["eval_repeats"]
        out["from_quat"] = timed(lambda: Rotation.from_quat(quat), br)
        ev = {k: np.load(os.path.join(base, v)) for k, v in case["eval"].items()}
        out["rotation_spline"] = {"build": timed(lambda: RotationSpline(times, rot), br)}
        out["slerp"] = {"build": timed(lambda: Slerp(times, rot), br)}
        for kind, t in ev.items():
            out["evaluations"] = int(t.shape[0])
            out["rotation_spline"]["eval_" + kind] = timed(lambda: spline(t), er)
            out["slerp"]["eval_" + kind] = timed(lambda: slerp(t), er)
    if "accuracy_times" in case:
        t = np.load(os.path.join(base, case["accuracy_times"]))
        files = case["accuracy_out"]
        np.save(os.path.join(base, files["rotation_spline"]), to_scalar_first(spline(t)))
        np.save(os.path.join(base, files["slerp"]), to_scalar_first(slerp(t)))
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: scipy_bench.py MANIFEST.json")
    path = sys.argv[1]
    with open(path, encoding="utf-8") as f:
        manifest = json.load(f)
    base = os.path.dirname(os.path.abspath(path))
    result = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "env": {k: os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_CORETYPE")},
        "cases": [run_case(c, base) for c in manifest["cases"]],
    }
    json.dump(result, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
