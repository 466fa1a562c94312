#!/usr/bin/python3
"""Plots of an evtrack sweep: reads OUT/plots/index.json (written by `evtrack sweep`).

Per sequence, into OUT/plots/:
  <seq>_pose.png    x, y, z [m] and roll, pitch, yaw [deg] of each column's first
                    finished trial (aligned as for the ATE) against the ground truth
  <seq>_lambda.png  the degeneracy factor lambda over time for every run with a
                    known lambda_th, the threshold line, and the frames tracked on the EM
  <seq>_snapshots.png  the `track --snapshot-at` images side by side (if any)

Usage: /usr/bin/python3 scripts/plot_sweep.py OUT/plots/index.json
Exit code 77 when matplotlib is not installed (the caller reports and skips).
"""
import csv
import json
import math
import os
import sys


def read_tum(path):
    t, p, q = [], [], []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith('#'):
                continue
            v = [float(x) for x in line.split()]
            if len(v) != 8:
                continue
            t.append(v[0])
            p.append(v[1:4])
            q.append(v[4:8])  # qx qy qz qw
    return t, p, q


def rpy_deg(q):
    """Z-Y-X (yaw-pitch-roll) angles of a unit quaternion (qx, qy, qz, qw), degrees."""
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    s = max(-1.0, min(1.0, 2 * (w * y - z * x)))
    pitch = math.asin(s)
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return [math.degrees(a) for a in (roll, pitch, yaw)]


def unwrap_deg(values):
    out = []
    offset = 0.0
    for i, v in enumerate(values):
        if i > 0:
            d = v + offset - out[-1]
            if d > 180:
                offset -= 360
            elif d < -180:
                offset += 360
        out.append(v + offset)
    return out


def read_frames(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def plot_pose(plt, seq, out_dir):
    gt = seq.get('groundtruth')
    runs = [r for r in seq['runs'] if 'trajectory' in r]
    if not gt or not runs:
        return None
    t_gt, p_gt, q_gt = read_tum(gt)
    if not t_gt:
        return None
    t0 = t_gt[0]
    fig, axes = plt.subplots(2, 3, figsize=(15, 7), sharex=True)
    labels = ['x [m]', 'y [m]', 'z [m]', 'roll [deg]', 'pitch [deg]', 'yaw [deg]']

    def draw(t, p, q, **kw):
        ts = [v - t0 for v in t]
        rpy = [rpy_deg(v) for v in q]
        for k in range(3):
            axes[0][k].plot(ts, [v[k] for v in p], **kw)
            axes[1][k].plot(ts, unwrap_deg([v[k] for v in rpy]), **kw)

    draw(t_gt, p_gt, q_gt, color='black', linewidth=2.0, label='GT')
    for r in runs:
        t, p, q = read_tum(r['trajectory'])
        if not t:
            continue
        name = r['column']
        if 'ate_cm' in r:
            name += ' (%.1f cm)' % r['ate_cm']
        if r.get('failed'):
            name += ' failed'
        draw(t, p, q, linewidth=1.0, label=name)
    for k in range(6):
        ax = axes[k // 3][k % 3]
        ax.set_ylabel(labels[k])
        ax.grid(True, alpha=0.3)
    for k in range(3):
        axes[1][k].set_xlabel('t [s]')
    axes[0][0].legend(fontsize=8, loc='best')
    fig.suptitle('%s: estimates (first trial, aligned) vs ground truth' % seq['name'])
    fig.tight_layout()
    path = os.path.join(out_dir, seq['label'] + '_pose.png')
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def plot_lambda(plt, seq, out_dir):
    runs = [r for r in seq['runs'] if 'frames_csv' in r and 'lambda_th' in r]
    series = []
    for r in runs:
        rows = read_frames(r['frames_csv'])
        if not rows or 'lambda' not in rows[0]:
            continue
        t = [float(x['t']) for x in rows]
        lam = [float(x['lambda']) for x in rows]
        em = [x.get('representation') == 'em' for x in rows]
        series.append((r, t, lam, em))
    if not series:
        return None
    fig, axes = plt.subplots(len(series), 1, figsize=(12, 2.6 * len(series) + 0.6), squeeze=False)
    for ax, (r, t, lam, em) in zip([a[0] for a in axes], series):
        t0 = t[0]
        ts = [v - t0 for v in t]
        ax.plot(ts, lam, linewidth=0.8, label='lambda (%s)' % r['column'])
        ax.axhline(r['lambda_th'], color='red', linestyle='--', linewidth=1.0,
                   label='lambda_th = %g' % r['lambda_th'])
        te = [ts[i] for i in range(len(ts)) if em[i]]
        le = [lam[i] for i in range(len(ts)) if em[i]]
        if te:
            ax.scatter(te, le, s=8, color='orange', zorder=3, label='tracked on EM (%d frames)' % len(te))
        if all(v > 0 for v in lam):
            ax.set_yscale('log')
        ax.set_ylabel('lambda')
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc='best')
    axes[-1][0].set_xlabel('t [s]')
    fig.suptitle('%s: degeneracy factor' % seq['name'])
    fig.tight_layout()
    path = os.path.join(out_dir, seq['label'] + '_lambda.png')
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def plot_snapshots(plt, seq, out_dir):
    snaps = seq.get('snapshots', [])
    if not snaps:
        return None
    import matplotlib.image as mpimg
    n = len(snaps)
    cols = min(n, 4)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.3 * rows), squeeze=False)
    for k in range(rows * cols):
        ax = axes[k // cols][k % cols]
        ax.axis('off')
        if k < n:
            ax.imshow(mpimg.imread(snaps[k]['path']), cmap='gray')
            ax.set_title('%s: %s' % (snaps[k]['column'], os.path.basename(snaps[k]['path'])), fontsize=7)
    fig.tight_layout()
    path = os.path.join(out_dir, seq['label'] + '_snapshots.png')
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def main(argv):
    if len(argv) != 2:
        sys.stderr.write('usage: plot_sweep.py OUT/plots/index.json\n')
        return 2
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.stderr.write('plot_sweep.py: matplotlib is not available (%s); '
                         'install python3-matplotlib (scripts/setup does)\n' % e)
        return 77
    with open(argv[1]) as f:
        index = json.load(f)
    out_dir = index.get('out', os.path.dirname(os.path.abspath(argv[1])))
    written = []
    for seq in index['sequences']:
        for fn in (plot_pose, plot_lambda, plot_snapshots):
            p = fn(plt, seq, out_dir)
            if p:
                written.append(p)
    for p in written:
        print(p)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
