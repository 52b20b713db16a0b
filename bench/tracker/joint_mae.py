#!/usr/bin/env python3
"""Joint-angle mean absolute error of estimate.csv against groundtruth.csv.

usage: joint_mae.py SEQ_DIR OUT_DIR [--skip-first]
Prints the MAE (degrees) per DOF and over the DOFs that move in the ground
truth, plus the worst frame.
"""
import csv
import math
import signal
import sys
signal.signal(signal.SIGPIPE, signal.SIG_DFL)


def read(path):
    with open(path) as f:
        r = csv.reader(f)
        header = next(r)
        rows = {int(row[0]): [float(v) for v in row[1:]] for row in r}
    return header[1:], rows


def main():
    seq, out = sys.argv[1], sys.argv[2]
    names, gt = read(seq + "/groundtruth.csv")
    _, est = read(out + "/estimate.csv")
    frames = sorted(f for f in est if f in gt and f > 0)
    per = [0.0] * len(names)
    moving = [max(gt[f][d] for f in gt) - min(gt[f][d] for f in gt) > 1e-9
              for d in range(len(names))]
    worst = (0.0, -1)
    for f in frames:
        e = [abs(math.degrees(est[f][d] - gt[f][d])) for d in range(len(names))]
        for d in range(len(names)):
            per[d] += e[d]
        m = sum(e[d] for d in range(len(names)) if moving[d]) / max(1, sum(moving))
        worst = max(worst, (m, f))
    n = max(1, len(frames))
    per = [p / n for p in per]
    tracked = [per[d] for d in range(len(names)) if moving[d]]
    mae = sum(tracked) / max(1, len(tracked))
    print("MAE %.2f deg over %d moving DOFs, %d frames; worst frame %d (%.1f)"
          % (mae, len(tracked), len(frames), worst[1], worst[0]))
    sys.stdout.flush(); print("  " + "  ".join("%s %.1f" % (names[d], per[d])
                           for d in range(len(names)) if moving[d]))


if __name__ == "__main__":
    main()
