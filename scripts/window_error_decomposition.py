#!/usr/bin/env python3
"""Splits a tracking run's short-term error (README, "Sliding-window
estimation") into what a window of recent frames can smooth and what it
cannot.

Input: a run of `evtrack track ... --map gt` (its frames.csv: stamps,
map_updated, lost and the reported position) and the sequence's ground truth
(TUM). With --map gt the estimate is in the ground truth's world frame, so the
position error e_k = p_est(t_k) - p_gt(t_k) needs no alignment (ground truth
linearly interpolated at t_k; lost frames skipped). Reported, in cm:
  rpe_1          RMS of |e_k+1 - e_k| (one frame: the frame-to-frame jitter),
  rpe            RMS of |e(t + delta) - e(t)| (`evtrack eval --rpe-delta` is the
                 same figure on relative poses, within rounding),
  per_map        the same on the mean error of the frames tracked against one
                 map (from one map_updated frame to the next): the error the
                 frames of one map share,
  within_map     the same on e_k minus its map's mean,
  map_autocorr   the autocorrelation of the per-map means (demeaned) at a lag of
                 1 and 2 maps (1 = a constant bias, 0 = independent maps),
  smoothed       the same on e_k averaged over a centred run of --span frames
                 (non-causal): what remains after removing every error faster
                 than that span, a floor for a window of --span frames.
--time-offset S restamps the estimate t -> t - S first (the lag of
`evtrack eval --fit-time-offset`).

  scripts/window_error_decomposition.py --gt SEQ/groundtruth.txt --frames RUN/frames.csv \\
      [--delta 0.1] [--span 5] [--time-offset 0] [--json]

No third-party modules (the standard library only)."""
import argparse
import bisect
import csv
import json
import math


def read_gt(path):
    t, p = [], []
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            v = line.split()
            t.append(float(v[0]))
            p.append((float(v[1]), float(v[2]), float(v[3])))
    return t, p


def interp(t_gt, p_gt, t):
    i = bisect.bisect_left(t_gt, t)
    if i < len(t_gt) and abs(t_gt[i] - t) < 1e-9:
        return p_gt[i]
    if i == 0 or i == len(t_gt):
        return None
    a = (t - t_gt[i - 1]) / (t_gt[i] - t_gt[i - 1])
    return tuple(x + a * (y - x) for x, y in zip(p_gt[i - 1], p_gt[i]))


def rpe(series, step):
    """RMS of |e[k + step] - e[k]| over the frames present at both (cm)."""
    acc = [sum((b - a)**2 for a, b in zip(series[k], series[k + step]))
           for k in range(len(series) - step)
           if series[k] is not None and series[k + step] is not None]
    return 100.0 * math.sqrt(sum(acc) / len(acc)) if acc else float('nan')


def decompose(t_gt, p_gt, rows, delta_s, span, time_offset_s):
    """rows: dicts of frames.csv. Returns the figures of the module doc."""
    err, seg = [], []  # per recorded frame (None: lost or outside the ground truth)
    stamps = []
    s = -1
    for r in rows:
        if r['map_updated'] == '1':
            s += 1
        t = float(r['t'])
        stamps.append(t)
        seg.append(s)
        g = interp(t_gt, p_gt, t - time_offset_s) if r['lost'] == '0' else None
        if g is None:
            err.append(None)
            continue
        err.append(tuple(float(r[k]) - x for k, x in zip(('tx', 'ty', 'tz'), g)))
    if len(stamps) < 2:
        raise SystemExit('error: fewer than 2 frames')
    dt = (stamps[-1] - stamps[0]) / (len(stamps) - 1)
    if any(abs((b - a) - dt) > 0.01 * dt for a, b in zip(stamps, stamps[1:])):
        raise SystemExit('error: the frames are not on a uniform grid (frames.csv of one evtrack track run?)')
    step = max(1, int(round(delta_s / dt)))
    groups = {}
    for e, k in zip(err, seg):
        if e is not None:
            groups.setdefault(k, []).append(e)
    mean = {k: tuple(sum(c) / len(v) for c in zip(*v)) for k, v in groups.items()}
    per_map = [mean[k] if e is not None else None for e, k in zip(err, seg)]
    within = [tuple(a - b for a, b in zip(e, mean[k])) if e is not None else None for e, k in zip(err, seg)]
    half = span // 2
    smoothed = []
    for i in range(len(err)):
        run = err[i - half:i + half + 1] if i >= half else []
        smoothed.append(
            tuple(sum(c) / span for c in zip(*run)) if len(run) == span and all(x is not None for x in run) else None)
    keys = sorted(mean)
    m = [mean[k] for k in keys]
    mu = tuple(sum(c) / len(m) for c in zip(*m))
    d = [tuple(a - b for a, b in zip(x, mu)) for x in m]
    var = sum(sum(c * c for c in x) for x in d) / len(d)

    def autocorr(lag):
        if len(d) <= lag or var == 0.0:
            return float('nan')
        return sum(sum(a * b for a, b in zip(d[i], d[i + lag])) for i in range(len(d) - lag)) / (len(d) - lag) / var

    return {
        'frames': len(err),
        'maps': len(keys),
        'delta_s': step * dt,
        'rpe_1_cm': rpe(err, 1),
        'rpe_cm': rpe(err, step),
        'per_map_cm': rpe(per_map, step),
        'within_map_cm': rpe(within, step),
        'map_autocorr_1': autocorr(1),
        'map_autocorr_2': autocorr(2),
        'smoothed_cm': rpe(smoothed, step),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--gt', required=True, help='ground truth (TUM)')
    ap.add_argument('--frames', required=True, help='frames.csv of evtrack track --map gt')
    ap.add_argument('--delta', type=float, default=0.1, help='RPE interval [s]')
    ap.add_argument('--span', type=int, default=5, help='frames of the centred average (odd)')
    ap.add_argument('--time-offset', type=float, default=0.0, help='restamp the estimate t -> t - this [s]')
    ap.add_argument('--json', action='store_true', help='one JSON object')
    a = ap.parse_args()
    if a.span < 1 or a.span % 2 == 0:
        raise SystemExit('error: --span must be odd and >= 1, got %d' % a.span)
    if not a.delta > 0:
        raise SystemExit('error: --delta must be > 0')
    t_gt, p_gt = read_gt(a.gt)
    with open(a.frames) as f:
        rows = list(csv.DictReader(f))
    for k in ('t', 'map_updated', 'lost', 'tx', 'ty', 'tz'):
        if rows and k not in rows[0]:
            raise SystemExit('error: %s: no column %s (a frames.csv of evtrack track?)' % (a.frames, k))
    r = decompose(t_gt, p_gt, rows, a.delta, a.span, a.time_offset)
    if a.json:
        print(json.dumps(r))
        return
    print('frames %d, maps %d, delta %.3f s' % (r['frames'], r['maps'], r['delta_s']))
    print('rpe over one frame %.3f cm, over delta %.3f cm' % (r['rpe_1_cm'], r['rpe_cm']))
    print('  per-map part %.3f cm (autocorrelation of the per-map errors: %.2f at 1 map, %.2f at 2)' %
          (r['per_map_cm'], r['map_autocorr_1'], r['map_autocorr_2']))
    print('  within-map part %.3f cm' % r['within_map_cm'])
    print('  after a centred %d-frame average %.3f cm' % (a.span, r['smoothed_cm']))


if __name__ == '__main__':
    main()
