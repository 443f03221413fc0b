"""One body's deflection map from `dss deflection --grid` CSV: xi, eta and the total (arcsec)
and the geoid height (m), equirectangular, with the grid's statistics in the title.
Usage: plot_deflection_map.py GRID.CSV STATS.JSON OUT.PNG"""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main(csv_path, stats_path, out_path):
    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    stats = json.loads(open(stats_path).read().split("dss deflection: ", 1)[1])
    lats, lons = np.unique(data["lat_deg"]), np.unique(data["lon_deg"])
    shape = (len(lats), len(lons))
    xi, eta = data["xi_arcsec"].reshape(shape), data["eta_arcsec"].reshape(shape)
    fields = [("ξ (north), arcsec", xi, "RdBu_r", True), ("η (east), arcsec", eta, "RdBu_r", True),
              ("total √(ξ² + η²), arcsec", np.hypot(xi, eta), "viridis", False),
              ("geoid height, m", data["undulation_m"].reshape(shape), "terrain", True)]
    fig, axes = plt.subplots(2, 2, figsize=(13, 7), constrained_layout=True)
    extent = [lons[0], lons[-1], lats[0], lats[-1]]
    for ax, (title, z, cmap, symmetric) in zip(axes.flat, fields):
        lim = np.percentile(np.abs(z), 99)
        kw = dict(vmin=-lim, vmax=lim) if symmetric else dict(vmin=0, vmax=lim)
        im = ax.imshow(z, origin="lower", extent=extent, cmap=cmap, aspect="auto", **kw)
        ax.set_title(title)
        ax.set_xlabel("east longitude, deg")
        ax.set_ylabel("latitude, deg")
        fig.colorbar(im, ax=ax, shrink=0.9)
    fig.suptitle(f"{stats['body'].capitalize()}: {stats['model']}; rms {stats['rms_deflection_arcsec']:.1f}″ "
                 f"(ξ {stats['rms_xi_arcsec']:.1f}″, η {stats['rms_eta_arcsec']:.1f}″), max "
                 f"{stats['max_deflection_arcsec']:.0f}″, on the reference surface, {stats['step_deg']}° grid")
    fig.savefig(out_path, dpi=90)
    print(f"deflection-maps: {out_path}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
