#!/usr/bin/python3
"""Tail of error / protection level (docs/integrity.md) from `dss montecarlo --figure integrity`'s integrity_frames.csv."""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main(src, dst):
    ratios = {"clean": [], "faulty": []}
    with open(src) as f:
        for row in csv.DictReader(f):
            if row["valid"] != "1" or float(row["pl_m"]) <= 0:
                continue
            key = "clean" if row["fault"] == "clean" else "faulty"
            ratios[key].append(float(row["err_m"]) / float(row["pl_m"]))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for key, style in (("clean", "-"), ("faulty", "--")):
        r = np.sort(np.array(ratios[key]))
        if r.size == 0:
            continue
        ccdf = 1.0 - np.arange(r.size) / r.size
        ax.semilogy(r, ccdf, style, label="%s frames (%d valid fixes)" % (key, r.size))
    # A Gaussian fix error scales as exp(-k^2/2) in the radius over sigma: the clean curve's
    # slope continued shows where 1e-7 would fall.
    for level, text in ((1e-3, "configured integrity risk 1e-3"), (1e-7, "1e-7")):
        ax.axhline(level, color="grey", lw=0.8)
        ax.text(0.02, level * 1.3, text, fontsize=8, color="grey")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_xlabel("error / protection level")
    ax.set_ylabel("fraction of fixes above")
    ax.set_ylim(1e-8, 1.1)
    ax.set_xlim(0, 1.6)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Horizontal error over protection level (integrity risk 1e-3)")
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    print("wrote", dst)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
