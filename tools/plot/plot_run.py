#!/usr/bin/env python3
"""PNG plots of a glider-sim run, laid out like the paper's Figures 6-8.

usage: plot_run.py RUN.csv [OUT_DIR]

RUN.csv has the columns t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rp1,rp2,rp3,m_b,delta_r in SI units
(glider-sim run --out). Writes into OUT_DIR (default: the CSV's folder):
  orientation.png  phi, theta, psi [deg] against t          (paper Fig. 6, right)
  position.png     x, y, z [m] against t                    (paper Fig. 7)
  path.png         3-D path, x-z and x-y projections        (paper Fig. 8)
  actuators.png    rudder, moving mass and ballast commands as flown
Depth z is positive down (NED); the plots draw it downwards as the paper does.
"""
import os
import sys

import numpy as np

from paper_figures import Track, plot_actuators, plot_orientation, plot_path, plot_position

COLUMNS = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
           "rp1", "rp2", "rp3", "m_b", "delta_r"]


def load_run(path):
    """The run as a dict of numpy arrays, one per column; refuses a CSV with other columns."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    if header != COLUMNS:
        raise ValueError(f"{path}: expected the columns {','.join(COLUMNS)}, got {','.join(header)}")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[0] < 2:
        raise ValueError(f"{path}: fewer than two samples")
    return {name: data[:, i] for i, name in enumerate(COLUMNS)}


def plot_run(csv_path, out_dir):
    """Writes the four PNG files; returns their paths."""
    run = load_run(csv_path)
    os.makedirs(out_dir, exist_ok=True)
    outputs = []
    for name, fn in [("orientation.png", plot_orientation), ("position.png", plot_position),
                     ("path.png", plot_path), ("actuators.png", plot_actuators)]:
        path = os.path.join(out_dir, name)
        fn([Track("", run)], path)
        outputs.append(path)
    return outputs


def main(argv):
    if len(argv) not in (2, 3):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    csv_path = argv[1]
    out_dir = argv[2] if len(argv) == 3 else (os.path.dirname(os.path.abspath(csv_path)))
    try:
        outputs = plot_run(csv_path, out_dir)
    except (OSError, ValueError) as e:
        print(f"plot_run: error: {e}", file=sys.stderr)
        return 2
    for p in outputs:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
