#!/usr/bin/python3
"""The Fig. 7 sweep of `dss montecarlo` written as a researcher would in vectorised numpy: the
peer for the speed comparison (scripts/bench-montecarlo). Same work per step: one orientation
(random heading, tilt N(0, 2 deg) per axis), the 10 brightest stars V <= 9 in the 20.2 x 15.2 deg
field, then all images at once: star and inclinometer noise, the solve g = (S^T S)^-1 S^T gamma
(eq. 25), the covariance (eq. 46-52) projected to north/east, and the error against the truth.

usage: montecarlo_numpy.py [--steps 300] [--images 500] [--sky SKY.csv] [--out fig7.csv]
SKY.csv is `dss montecarlo --write-sky`'s table (x,y,z,v_mag, brightest first); without it the
script draws the same kind of synthetic sky itself.
"""
import argparse
import sys
import time

import numpy as np

A_WGS84 = 6378137.0
F_WGS84 = 1.0 / 298.257223563
E2 = F_WGS84 * (2.0 - F_WGS84)
ARCSEC = np.pi / 180.0 / 3600.0
# Allen's cumulative star counts N(V <= m), as the C++ synthetic sky.
COUNTS_M = np.array([-1.5, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9.5, 10.0])
COUNTS_N = np.array([1, 4, 13, 41, 138, 530, 1620, 4850, 14300, 41000, 117000, 190000, 324000.0])


def synthetic_sky(mag_limit, rng):
    n = int(round(np.exp(np.interp(mag_limit, COUNTS_M, np.log(COUNTS_N)))))
    count = np.maximum(1.0, np.arange(n) + rng.random(n))
    v = np.interp(np.log(count), np.log(COUNTS_N), COUNTS_M)
    z = 2.0 * rng.random(n) - 1.0
    az = 2.0 * np.pi * rng.random(n)
    r = np.sqrt(1.0 - z * z)
    return np.column_stack([r * np.cos(az), r * np.sin(az), z]), v


def rot1(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def rot2(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def rot3(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def c_fn(lon, lat, heading):
    sl, cl, sp, cp, ss, cs = np.sin(lon), np.cos(lon), np.sin(lat), np.cos(lat), np.sin(heading), np.cos(heading)
    return np.array([[-sl * ss - cl * cs * sp, cl * sp * ss - cs * sl, -cl * cp],
                     [cl * ss - cs * sl * sp, cl * cs + sl * sp * ss, -cp * sl],
                     [cp * cs, -cp * ss, -sp]])


def radii(lat):
    w2 = 1.0 - E2 * np.sin(lat) ** 2
    return A_WGS84 * (1.0 - E2) / (w2 * np.sqrt(w2)), A_WGS84 / np.sqrt(w2)


def run(args):
    rng = np.random.default_rng(args.seed)
    if args.sky:
        sky = np.loadtxt(args.sky, delimiter=",", skiprows=1, usecols=(1, 2, 3, 4))
        dirs_i, vmag = sky[:, :3], sky[:, 3]
    else:
        dirs_i, vmag = synthetic_sky(9.0, rng)
    dirs_i = dirs_i[vmag <= 9.0]
    lat, lon = np.radians(43.7735), np.radians(-79.5019)
    m_rad, n_rad = radii(lat)
    r_mean = np.sqrt(m_rad * n_rad)
    g_f_true = -np.array([np.cos(lon) * np.cos(lat), np.sin(lon) * np.cos(lat), np.sin(lat)])
    c_fi = rot3(0.0)
    tan_x, tan_y = 0.5 * 2592 * 2.2e-6 / 16e-3, 0.5 * 1944 * 2.2e-6 / 16e-3
    noise_m = np.linspace(6.0, 1800.0, args.steps)
    ni = args.images
    rows = []
    t0 = time.perf_counter()
    for noise in noise_m:
        sig = noise / r_mean
        heading = 2 * np.pi * rng.random()
        beta, gamma = np.radians(2.0) * rng.standard_normal(2)
        c_an = rot1(gamma) @ rot2(beta) @ np.diag([1.0, -1.0, -1.0])
        c_fs = c_fn(lon, lat, heading) @ c_an.T          # c_sa = identity
        c_si = c_fs.T @ c_fi
        s_all = dirs_i @ c_si.T                           # every star in F_S
        z = s_all[:, 2]
        inside = (z > 0) & (np.abs(s_all[:, 0]) <= tan_x * z) & (np.abs(s_all[:, 1]) <= tan_y * z)
        idx = np.flatnonzero(inside)[:10]                 # the sky is sorted brightest first
        s_s = s_all[idx]
        s_f = (dirs_i[idx]) @ c_fi.T
        g_s_true = c_fs.T @ g_f_true
        theta_x = np.arctan2(-g_s_true[1], -g_s_true[2])
        theta_y = np.arctan2(g_s_true[0], -g_s_true[2])
        # Tangent pair of every star, then noise on all images at once.
        helper = np.where(np.abs(s_s[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
        ta = np.cross(s_s, helper)
        ta /= np.linalg.norm(ta, axis=1, keepdims=True)
        tb = np.cross(s_s, ta)
        nab = sig * rng.standard_normal((ni, len(idx), 2))
        s_noisy = s_s + nab[..., :1] * ta + nab[..., 1:] * tb
        s_noisy /= np.linalg.norm(s_noisy, axis=2, keepdims=True)
        th = np.array([theta_x, theta_y]) + sig * rng.standard_normal((ni, 2))
        n_x = np.stack([np.zeros(ni), np.cos(th[:, 0]), -np.sin(th[:, 0])], axis=1)
        n_y = np.stack([np.cos(th[:, 1]), np.zeros(ni), np.sin(th[:, 1])], axis=1)
        g_s = np.cross(n_x, n_y)
        g_s /= np.linalg.norm(g_s, axis=1, keepdims=True)
        # Solve, per image.
        sf = np.broadcast_to(s_f, (ni,) + s_f.shape)
        gam = np.einsum("nij,nj->ni", s_noisy, g_s)
        h = np.einsum("nij,nik->njk", sf, sf)
        h_inv = np.linalg.inv(h)
        g = np.einsum("njk,nk->nj", h_inv, np.einsum("nij,ni->nj", sf, gam))
        g /= np.linalg.norm(g, axis=1, keepdims=True)
        # Covariance, per image (eq. 46-48).
        p_i = sig ** 2 * (1.0 - gam ** 2)
        star_term = np.einsum("ni,nij,nik->njk", p_i, sf, sf)
        g_k = np.einsum("nij,nik->njk", sf, s_noisy)
        r_g = sig ** 2 * (np.eye(3) - np.einsum("nj,nk->njk", g_s, g_s))
        middle = star_term + g_k @ r_g @ np.transpose(g_k, (0, 2, 1))
        p = h_inv @ middle @ h_inv
        # Position and north/east projection (eq. 49-52).
        lat_s = np.arctan2(-g[:, 2], np.hypot(g[:, 0], g[:, 1]))
        lon_s = np.arctan2(-g[:, 1], -g[:, 0])
        sp, cp, sl, cl = np.sin(lat_s), np.cos(lat_s), np.sin(lon_s), np.cos(lon_s)
        north = np.stack([-sp * cl, -sp * sl, cp], axis=1)
        east = np.stack([-sl, cl, np.zeros(ni)], axis=1)
        a = np.stack([north, east], axis=2)
        m_s, n_s = radii(lat_s)
        scale = np.stack([m_s, n_s], axis=1)
        cov = np.einsum("nji,njk,nkl->nil", a, p, a) * scale[:, :, None] * scale[:, None, :]
        err = np.stack([m_rad * (lat_s - lat),
                        n_rad * np.cos(lat) * (np.mod(lon_s - lon + np.pi, 2 * np.pi) - np.pi)], axis=1)
        pred = cov.mean(axis=0)
        emp = np.einsum("ni,nj->ij", err, err) / ni
        rows.append((noise, *np.sqrt(np.diag(pred)), *np.sqrt(np.diag(emp)),
                     np.sqrt(np.trace(pred)), np.sqrt(np.trace(emp))))
    secs = time.perf_counter() - t0
    rows = np.array(rows)
    if args.out:
        np.savetxt(args.out, rows, delimiter=",", fmt="%.4f", comments="",
                   header="noise_m,pred_north_m,pred_east_m,emp_north_m,emp_east_m,pred_geo_m,emp_geo_m")
    med = np.median(rows[:, [1, 2, 5]] / rows[:, [3, 4, 6]], axis=0)
    fixes = args.steps * ni
    print(f"numpy: median predicted/empirical: north {med[0]:.3f}, east {med[1]:.3f}, "
          f"sigma_geo {med[2]:.3f}", file=sys.stderr)
    print(f"numpy: fig7: {fixes} fixes in {secs:.3f} s on 1 thread: {fixes / secs:.0f} fixes/s",
          file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--images", type=int, default=500)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--sky", help="sky table from `dss montecarlo --write-sky`")
    p.add_argument("--out", help="CSV of the sweep")
    run(p.parse_args())


if __name__ == "__main__":
    main()
