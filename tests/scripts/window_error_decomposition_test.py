#!/usr/bin/env python3
"""scripts/window_error_decomposition.py on a run with a known answer: a
ground truth moving at constant velocity (frames between its samples, so the
interpolation is used), an error that is a ramp across maps (a * map index
along x) plus a zero-mean pattern inside each map of 5 frames (b * (j - 2)
along y), one lost frame with a garbage pose. Usage: TEST.py SCRIPTS_DIR"""
import importlib.util
import math
import os
import sys
import unittest

SCRIPTS = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '..', '..', 'scripts')
spec = importlib.util.spec_from_file_location('wed', os.path.join(SCRIPTS, 'window_error_decomposition.py'))
wed = importlib.util.module_from_spec(spec)
spec.loader.exec_module(wed)

A, B = 0.002, 0.001  # m
N, PER_MAP = 300, 5
V = (0.1, -0.2, 0.3)  # m/s
T0 = 1600000000.0


def scene(lost=()):
    t_gt = [T0 + 0.005 * i for i in range(-2, 2 * N + 4)]
    p_gt = [tuple(v * (t - T0) for v in V) for t in t_gt]
    rows = []
    for k in range(N):
        t = T0 + 0.0025 + 0.01 * k  # between two ground-truth samples
        m, j = divmod(k, PER_MAP)
        g = tuple(v * (t - T0) for v in V)
        p = (g[0] + A * m, g[1] + B * (j - 2), g[2])
        if k in lost:
            p = (1e3, -1e3, 5e2)
        rows.append({'t': '%.9f' % t, 'map_updated': '1' if j == 0 else '0', 'lost': '1' if k in lost else '0',
                     'tx': repr(p[0]), 'ty': repr(p[1]), 'tz': repr(p[2])})
    return t_gt, p_gt, rows


class WindowErrorDecomposition(unittest.TestCase):

    def test_known_split(self):
        t_gt, p_gt, rows = scene()
        r = wed.decompose(t_gt, p_gt, rows, 0.1, 5, 0.0)
        self.assertEqual(r['frames'], N)
        self.assertEqual(r['maps'], N // PER_MAP)
        self.assertAlmostEqual(r['delta_s'], 0.1, places=9)
        # Over 10 frames (2 maps): the ramp moves by 2a, the in-map pattern repeats.
        self.assertAlmostEqual(r['rpe_cm'], 100 * 2 * A, places=9)
        self.assertAlmostEqual(r['per_map_cm'], 100 * 2 * A, places=9)
        self.assertAlmostEqual(r['within_map_cm'], 0.0, places=9)
        # A centred 5-frame average removes the in-map pattern, keeps the ramp.
        self.assertAlmostEqual(r['smoothed_cm'], 100 * 2 * A, places=9)
        # One frame: b inside a map, (a, -4b) across the 59 map changes.
        inner, across = N - 1 - (N // PER_MAP - 1), N // PER_MAP - 1
        expect = 100 * math.sqrt((inner * B**2 + across * (A**2 + 16 * B**2)) / (N - 1))
        self.assertAlmostEqual(r['rpe_1_cm'], expect, places=9)
        # Autocorrelation of a demeaned ramp 0..M-1.
        M = N // PER_MAP
        d = [m - (M - 1) / 2 for m in range(M)]
        var = sum(x * x for x in d) / M
        ac1 = sum(d[i] * d[i + 1] for i in range(M - 1)) / (M - 1) / var
        self.assertAlmostEqual(r['map_autocorr_1'], ac1, places=9)
        self.assertGreater(r['map_autocorr_1'], 0.9)

    def test_lost_frame_is_skipped(self):
        t_gt, p_gt, rows = scene(lost={37})
        r = wed.decompose(t_gt, p_gt, rows, 0.1, 5, 0.0)
        self.assertAlmostEqual(r['per_map_cm'], 100 * 2 * A, places=9)
        self.assertAlmostEqual(r['within_map_cm'], 0.0, places=9)
        self.assertAlmostEqual(r['rpe_cm'], 100 * 2 * A, places=9)

    def test_time_offset_restamps_the_estimate(self):
        # Shifting by S adds the constant V * S to every error: differences unchanged,
        # but the ground truth is read at t - S (outside it: the frame is skipped).
        t_gt, p_gt, rows = scene()
        r = wed.decompose(t_gt, p_gt, rows, 0.1, 5, 0.0125)
        self.assertAlmostEqual(r['rpe_cm'], 100 * 2 * A, places=9)
        # 0.9575 s back: the first 95 frames (19 whole maps) have no ground truth.
        r0 = wed.decompose(t_gt, p_gt, rows, 0.1, 5, 0.9575)
        self.assertEqual(r0['maps'], N // PER_MAP - 19)
        self.assertAlmostEqual(r0['per_map_cm'], 100 * 2 * A, places=9)
        self.assertAlmostEqual(r0['within_map_cm'], 0.0, places=9)

    def test_refuses_frames_off_the_grid(self):
        t_gt, p_gt, rows = scene()
        del rows[100]
        with self.assertRaises(SystemExit):
            wed.decompose(t_gt, p_gt, rows, 0.1, 5, 0.0)


if __name__ == '__main__':
    unittest.main()
