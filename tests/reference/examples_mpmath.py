#!/usr/bin/env python3
"""Independent reference for the paper's Examples 1-3, in mpmath (50 significant digits).

Regenerate (from the workspace root, /work/main):

    for i in 1 2 3; do
        cargo run -q -p g3motion -- solve assets/examples/example$i.json > /tmp/example$i.solution.json
    done
    python3 tests/reference/examples_mpmath.py /tmp/example1.solution.json \
        /tmp/example2.solution.json /tmp/example3.solution.json

(`g3motion solve` exits with status 2 when a segment has no admissible solution, as Example 1's
third segment; the JSON is complete all the same.) Without the CLI, the same documents come from
the solver crate alone:

    cargo run -q -p g3motion-solver --example write_solutions -- /tmp

(requires mpmath: `pip install mpmath`; the run takes a few seconds.) The result is written to
tests/reference/examples_reference.json, which crates/solver/tests/paper_examples.rs reads.

The input is the *solved* document, so that the data are those actually interpolated: U^[2]
after the modifications of Algorithm 1 and U^[3] computed by it (Examples 2, 3). Every number
is taken exactly as the f64 it denotes.

Per segment l (keyframes l-1, l), nothing of the solver is reused:
  1. alpha, beta of (7), (8): LU solves with the 4x4 frame (Q_0, Q_1, U_0, U_1);
  2. the quartic (21) and V(u) of (20), transcribed from the paper; a leading coefficient below
     1e-30 relative to the largest one is taken as zero (Example 1, segment 1: the data make
     beta_{0,1} = beta_{0,3} = 0 exactly, so the quartic is a cubic);
  3. all roots by mpmath.polyroots; real = imaginary part below 1e-30 relative (an ambiguous
     root, between 1e-30 and 1e-12, aborts);
  4. admissible: u > 0 and V(u) > 0; phi_{0,1} = (u v)^(1/4), phi_{1,1} = u / phi_{0,1} (19);
  5. the other ten unknowns NOT from (16): with phi_{0,1}, phi_{1,1} fixed, conditions (3) with
     lambda_{j,0} = 1 are linear in lambda_{j,1..3}, X_j = 2 lambda_{j,1} phi_{j,1} + phi_{j,2},
     Y_j = 3 lambda_{j,2} phi_{j,1} + 3 lambda_{j,1} phi_{j,2} + phi_{j,3} and B_2:
       B_1 = Q_0 + (lambda_{0,1} Q_0 + phi_{0,1} U_0) / 4,  B_3 = Q_1 - (lambda_{1,1} Q_1 + phi_{1,1} U_1) / 4,
       12 (B_2 - 2 B_1 + Q_0) = lambda_{0,2} Q_0 + X_0 U_0 + phi_{0,1}^2 U_0^[2],
       12 (Q_1 - 2 B_3 + B_2) = lambda_{1,2} Q_1 + X_1 U_1 + phi_{1,1}^2 U_1^[2],
       24 (B_3 - 3 B_2 + 3 B_1 - Q_0) = lambda_{0,3} Q_0 + Y_0 U_0
                                       + 3 (phi_{0,1} X_0 - lambda_{0,1} phi_{0,1}^2) U_0^[2] + phi_{0,1}^3 U_0^[3],
       24 (Q_1 - 3 B_3 + 3 B_2 - B_1) = lambda_{1,3} Q_1 + Y_1 U_1
                                       + 3 (phi_{1,1} X_1 - lambda_{1,1} phi_{1,1}^2) U_1^[2] + phi_{1,1}^3 U_1^[3]
     (using 3 (lambda phi^2 + phi phi_2) = 3 (phi X - lambda phi^2)): 16 equations, 14 unknowns,
     solved by least squares (normal equations); a residual above 1e-30 means (u, v) is not a solution and aborts;
  6. the arc length in R^4 of q = sum B_i b_i^4 over [0, 1] by mpmath.quad; the chosen candidate
     is the one of minimal length, as in the paper.
"""

import json
import os
import sys

import mpmath as mp

mp.mp.dps = 50

LEAD_ZERO = mp.mpf("1e-30")
REAL_TOL = mp.mpf("1e-30")
AMBIGUOUS = mp.mpf("1e-12")
RESIDUAL_TOL = mp.mpf("1e-30")


def vec(x):
    return mp.matrix([mp.mpf(float(t)) for t in x])


def frame_coords(q, u, w):
    f = mp.matrix(4, 4)
    cols = [q[0], q[1], u[0], u[1]]
    for c in range(4):
        for r in range(4):
            f[r, c] = cols[c][r]
    return mp.lu_solve(f, w)


def quartic(a, b):
    """Coefficients of (21), increasing powers, and V(u) of (20) as (numerator coefficients, den)."""
    a01, a02, a03 = a[0][1], a[0][2], a[0][3]
    a10, a12, a13 = a[1][0], a[1][2], a[1][3]
    b01, b03 = b[0][1], b[0][3]
    b10, b12 = b[1][0], b[1][2]
    big_b0 = a03 * b01 - a01 * b03
    big_b1 = a12 * b10 - a10 * b12
    big_a = (-3 * a03 * b10 - 3 * a02 * a03 * b12 - 3 * a12 * b01 - 3 * a12 * a13 * b03
             - 9 * a12**2 * a03**2 + 9 * a02 * a12 * a13 * a03 + 9 * a01 * a02 * a12
             + 9 * a10 * (a01 + a03 * a13) + b12 * b03)
    c4 = (a12 * b10 - a10 * b12) * (a03 * b01 - a01 * b03)
    c3 = 6 * (a12**2 * (a03 * b01 - a01 * b03) + a03**2 * a12 * b10 - a10 * a03**2 * b12)
    c2 = -4 * big_a
    c1 = 144 * a12 * a03
    c0 = mp.mpf(144)
    num = [12 * a12, 6 * a12**2 * a03, a03 * big_b1]
    den = 2 * a12 * (3 * a02 * a03 - b03) + 6 * a10 * a03
    return [c0, c1, c2, c3, c4], num, den, big_b0


def real_roots(c):
    c = list(c)
    big = max(abs(x) for x in c)
    while len(c) > 1 and abs(c[-1]) < LEAD_ZERO * big:
        c.pop()
    degree = len(c) - 1
    if degree == 0:
        return [], degree
    zs = mp.polyroots(c[::-1], maxsteps=2000, extraprec=400)
    out = []
    for z in zs:
        z = mp.mpc(z)
        rel = abs(z.imag) / max(abs(z), mp.mpf(1))
        if rel < REAL_TOL:
            out.append(z.real)
        elif rel < AMBIGUOUS:
            raise SystemExit(f"ambiguous root {z} of {c}")
    out.sort()
    return out, degree


def rest_of_unknowns(q, u, u2, u3, p0, p1):
    """lambda, phi and the control points from (3) with phi_{0,1}, phi_{1,1} fixed (see step 5)."""
    # Unknowns: l01 l02 l03 X0 Y0 l11 l12 l13 X1 Y1 B2(4) -> 14.
    n = 14
    rows = []
    rhs = []

    def eq(coef_of, const):
        # coef_of: dict index -> 4-vector; const: 4-vector; equation sum coef * x = const.
        for r in range(4):
            row = [mp.mpf(0)] * n
            for k, v in coef_of.items():
                row[k] += v[r]
            rows.append(row)
            rhs.append(const[r])

    Q0, Q1, U0, U1 = q[0], q[1], u[0], u[1]
    A0, A1, C0, C1 = u2[0], u2[1], u3[0], u3[1]
    B2 = {10 + i: mp.matrix([1 if r == i else 0 for r in range(4)]) for i in range(4)}
    # B1 = Q0 + (l01 Q0 + p0 U0)/4 = b1c + l01 * Q0/4 ; B3 = Q1 - (l11 Q1 + p1 U1)/4 = b3c - l11 * Q1/4
    b1c = Q0 + U0 * (p0 / 4)
    b3c = Q1 - U1 * (p1 / 4)

    def add(d, k, v):
        d[k] = d.get(k, mp.matrix(4, 1)) + v

    # 12 (B2 - 2 B1 + Q0) - l02 Q0 - X0 U0 = p0^2 A0
    d = {}
    for k, v in B2.items():
        add(d, k, 12 * v)
    add(d, 0, -24 * Q0 / 4)
    add(d, 1, -Q0)
    add(d, 3, -U0)
    eq(d, A0 * p0**2 - 12 * (-2 * b1c + Q0))
    # 12 (Q1 - 2 B3 + B2) - l12 Q1 - X1 U1 = p1^2 A1
    d = {}
    for k, v in B2.items():
        add(d, k, 12 * v)
    add(d, 5, 24 * Q1 / 4)
    add(d, 6, -Q1)
    add(d, 8, -U1)
    eq(d, A1 * p1**2 - 12 * (Q1 - 2 * b3c))
    # 24 (B3 - 3 B2 + 3 B1 - Q0) - l03 Q0 - Y0 U0 - 3 p0 X0 A0 + 3 l01 p0^2 A0 = p0^3 C0
    d = {}
    for k, v in B2.items():
        add(d, k, -72 * v)
    add(d, 5, -24 * Q1 / 4)
    add(d, 0, 72 * Q0 / 4 + 3 * p0**2 * A0)
    add(d, 2, -Q0)
    add(d, 4, -U0)
    add(d, 3, -3 * p0 * A0)
    eq(d, C0 * p0**3 - 24 * (b3c + 3 * b1c - Q0))
    # 24 (Q1 - 3 B3 + 3 B2 - B1) - l13 Q1 - Y1 U1 - 3 p1 X1 A1 + 3 l11 p1^2 A1 = p1^3 C1
    d = {}
    for k, v in B2.items():
        add(d, k, 72 * v)
    add(d, 5, 72 * Q1 / 4 + 3 * p1**2 * A1)
    add(d, 0, -24 * Q0 / 4)
    add(d, 7, -Q1)
    add(d, 9, -U1)
    add(d, 8, -3 * p1 * A1)
    eq(d, C1 * p1**3 - 24 * (Q1 - 3 * b3c - b1c))

    m = mp.matrix(rows)
    bvec = mp.matrix(rhs)
    # Least squares by the normal equations (50 digits leave ample room for their conditioning).
    x = mp.lu_solve(m.T * m, m.T * bvec)
    res = mp.norm(m * x - bvec)
    scale = max(abs(v) for v in rhs) + 1
    if res > RESIDUAL_TOL * scale:
        raise SystemExit(f"(3) not solvable at phi = {p0}, {p1}: residual {res}")
    l01, l02, l03, x0, y0, l11, l12, l13, x1, y1 = [x[i] for i in range(10)]
    b2 = mp.matrix([x[10 + i] for i in range(4)])
    f02 = x0 - 2 * l01 * p0
    f03 = y0 - 3 * l02 * p0 - 3 * l01 * f02
    f12 = x1 - 2 * l11 * p1
    f13 = y1 - 3 * l12 * p1 - 3 * l11 * f12
    b1 = b1c + Q0 * (l01 / 4)
    b3 = b3c - Q1 * (l11 / 4)
    control = [Q0, b1, b2, b3, Q1]
    lam = [[l01, l02, l03], [l11, l12, l13]]
    phi = [[p0, f02, f03], [p1, f12, f13]]
    return lam, phi, control, res


def length(b):
    def speed(t):
        s = 1 - t
        d = [(b[i + 1] - b[i]) * 4 for i in range(4)]
        v = d[0] * s**3 + d[1] * (3 * s**2 * t) + d[2] * (3 * s * t**2) + d[3] * t**3
        return mp.sqrt(sum(v[r] ** 2 for r in range(4)))

    return mp.quad(speed, [0, 0.25, 0.5, 0.75, 1])


def f(x):
    return float(x)


def example(path):
    doc = json.load(open(path))
    kf = doc["keyframes"]
    out = {"source": os.path.basename(path), "keyframes": [], "segments": []}
    for k in kf:
        out["keyframes"].append({key: k[key] for key in ("q", "u", "u2", "u3")})
    for l in range(1, len(kf)):
        ends = [kf[l - 1], kf[l]]
        q = [vec(e["q"]) for e in ends]
        u = [vec(e["u"]) for e in ends]
        u2 = [vec(e["u2"]) for e in ends]
        u3 = [vec(e["u3"]) for e in ends]
        a = [frame_coords(q, u, u2[j]) for j in range(2)]
        b = [frame_coords(q, u, u3[j]) for j in range(2)]
        c, num, den, _ = quartic(a, b)
        roots, degree = real_roots(c)
        seg = {"segment": l, "degree": degree, "quartic": [f(x) for x in c], "roots": [f(r) for r in roots],
               "root_v": [], "admissible_u": [], "admissible_v": [], "phi": [], "lambda": [], "lengths": [],
               "residual_of_3": [], "chosen": None}
        for r in roots:
            v = (num[0] + num[1] * r + num[2] * r**2) / den
            seg["root_v"].append(f(v))
            if r > 0 and v > 0:
                p0 = mp.root(r * v, 4)
                p1 = r / p0
                lam, phi, control, res = rest_of_unknowns(q, u, u2, u3, p0, p1)
                seg["admissible_u"].append(f(r))
                seg["admissible_v"].append(f(v))
                seg["phi"].append([[f(x) for x in row] for row in phi])
                seg["lambda"].append([[f(x) for x in row] for row in lam])
                seg["lengths"].append(f(length(control)))
                seg["residual_of_3"].append(f(res))
        if seg["lengths"]:
            seg["chosen"] = min(range(len(seg["lengths"])), key=lambda i: seg["lengths"][i])
        out["segments"].append(seg)
        print(f"{out['source']} segment {l}: degree {degree}, real roots {[mp.nstr(r, 12) for r in roots]}, "
              f"admissible {seg['admissible_u']}, lengths {seg['lengths']}, chosen {seg['chosen']}",
              file=sys.stderr)
    return out


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    result = {
        "generator": "tests/reference/examples_mpmath.py",
        "mpmath_dps": mp.mp.dps,
        "examples": [example(p) for p in sys.argv[1:]],
    }
    here = os.path.dirname(os.path.abspath(__file__))
    target = os.path.join(here, "examples_reference.json")
    with open(target, "w") as fh:
        json.dump(result, fh, indent=1)
        fh.write("\n")
    print(f"wrote {target}", file=sys.stderr)


if __name__ == "__main__":
    main()
