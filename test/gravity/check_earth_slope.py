"""The EGM96 deflection of `dss deflection --body earth` against an independent reading of the
same grid: numpy reads the .gtx, a bicubic scipy spline differentiates it, and the slope is
turned into xi = -dN / (M dphi), eta = -dN / (N cos(phi) dlambda) on WGS 84 here.
Usage: check_earth_slope.py DSS GTX   (exit 1 naming each disagreement)
"""
import json
import math
import subprocess
import sys

import numpy as np
from scipy.interpolate import RectBivariateSpline

A, F = 6378137.0, 1 / 298.257223563
E2 = F * (2 - F)
ARCSEC = math.pi / (180 * 3600)
SITES = [(28.0, 86.0), (19.5, -155.5), (46.5, 10.0), (-33.9, 18.4), (-23.6, 133.9), (60.2, 24.9)]
TOL_ARCSEC = 1.5  # bilinear interpolation of node slopes vs a bicubic spline's derivative, off the nodes


def read_gtx(path):
    with open(path, "rb") as f:
        lat0, lon0, dlat, dlon = np.frombuffer(f.read(32), ">f8")
        rows, cols = np.frombuffer(f.read(8), ">i4")
        h = np.frombuffer(f.read(), ">f4").reshape(rows, cols).astype(float)
    return lat0 + dlat * np.arange(rows), lon0 + dlon * np.arange(cols), h


def main(dss, gtx):
    lats, lons, h = read_gtx(gtx)
    # Wrap a few columns around so the spline is smooth across the date line.
    lons_w = np.concatenate([lons[-4:] - 360, lons, lons[:4] + 360])
    h_w = np.concatenate([h[:, -4:], h, h[:, :4]], axis=1)
    spline = RectBivariateSpline(np.radians(lats), np.radians(lons_w), h_w, kx=3, ky=3)
    failures = []
    for lat, lon in SITES:
        out = subprocess.run([dss, "deflection", "--body", "earth", "--lat-deg", str(lat), "--lon-deg", str(lon),
                              "--json"], capture_output=True, text=True, timeout=30, check=True).stdout
        got = json.loads(out)
        p, l = math.radians(lat), math.radians(lon)
        w = math.sqrt(1 - E2 * math.sin(p) ** 2)
        m_rad, n_rad = A * (1 - E2) / w ** 3, A / w
        xi = -spline(p, l, dx=1)[0, 0] / m_rad / ARCSEC
        eta = -spline(p, l, dy=1)[0, 0] / (n_rad * math.cos(p)) / ARCSEC
        n = spline(p, l)[0, 0]
        print(f"{lat:7.2f} {lon:8.2f}: xi {got['xi_arcsec']:8.3f} vs {xi:8.3f}, eta {got['eta_arcsec']:8.3f} vs "
              f"{eta:8.3f}, N {got['undulation_m']:8.3f} vs {n:8.3f} m")
        if abs(got["xi_arcsec"] - xi) > TOL_ARCSEC or abs(got["eta_arcsec"] - eta) > TOL_ARCSEC:
            failures.append(f"{lat}, {lon}: deflection differs by more than {TOL_ARCSEC} arcsec")
        if abs(got["undulation_m"] - n) > 0.1:
            failures.append(f"{lat}, {lon}: geoid height differs by more than 0.1 m")
    for f in failures:
        print("FAIL:", f)
    print("check_earth_slope: " + ("failed" if failures else "passed"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
