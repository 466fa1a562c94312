#!/usr/bin/env python3
"""Fits the white-noise-acceleration model of the sliding window's
constant-velocity prior (costs/pose_factors.h) to a ground-truth trajectory.

The body twist nu = [v; w] is modelled as a Wiener process with power spectral
density q per axis; over a step dt its increment has variance q dt. This
script resamples the TUM trajectory at --dt (nearest pose), forms the mean
body twists over consecutive steps (v = R^T dp / dt, w = Log(R_a^T R_b) / dt)
and reports sigma_acc = sqrt(mean(dnu^2) / dt) for translation and rotation
(the estimator keys estimator.sigma_acc_trans / sigma_acc_rot).

  scripts/fit_white_noise_acceleration.py SEQ/groundtruth.txt [--dt 0.01]

No third-party modules (the standard library only)."""
import argparse
import math


def qmul(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def qinv(a):
    return (-a[0], -a[1], -a[2], a[3])


def rotate(q, v):
    return qmul(qmul(q, (v[0], v[1], v[2], 0.0)), qinv(q))[:3]


def qlog(q):
    x, y, z, w = q
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    n = math.sqrt(x * x + y * y + z * z)
    if n < 1e-12:
        return (2 * x, 2 * y, 2 * z)
    a = 2 * math.atan2(n, w)
    return (a * x / n, a * y / n, a * z / n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("groundtruth", nargs="+", help="TUM files: t tx ty tz qx qy qz qw")
    ap.add_argument("--dt", type=float, default=0.01, help="step [s] (the tracking period)")
    args = ap.parse_args()
    for path in args.groundtruth:
        rows = [list(map(float, l.split())) for l in open(path) if l.strip() and not l.startswith("#")]
        if len(rows) < 4:
            raise SystemExit(f"{path}: fewer than 4 poses")
        poses, j, t = [], 0, rows[0][0]
        while t <= rows[-1][0]:
            while j + 1 < len(rows) and rows[j + 1][0] < t:
                j += 1
            k = j + 1 if j + 1 < len(rows) and abs(rows[j + 1][0] - t) < abs(rows[j][0] - t) else j
            poses.append(rows[k])
            t += args.dt
        twists = []
        for a, b in zip(poses, poses[1:]):
            qa, qb = tuple(a[4:8]), tuple(b[4:8])
            v = rotate(qinv(qa), [b[i] - a[i] for i in (1, 2, 3)])
            w = qlog(qmul(qinv(qa), qb))
            twists.append([x / args.dt for x in list(v) + list(w)])
        d = [[b[i] - a[i] for i in range(6)] for a, b in zip(twists, twists[1:])]
        n = len(d)
        q_t = sum(sum(x[i] ** 2 for i in range(3)) for x in d) / (3 * n) / args.dt
        q_r = sum(sum(x[i] ** 2 for i in range(3, 6)) for x in d) / (3 * n) / args.dt
        print(f"{path}: sigma_acc_trans {math.sqrt(q_t):.3f} m/s^2/sqrt(Hz), "
              f"sigma_acc_rot {math.sqrt(q_r):.3f} rad/s^2/sqrt(Hz) ({n} steps of {args.dt} s)")


if __name__ == "__main__":
    main()
