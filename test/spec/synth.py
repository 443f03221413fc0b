"""Synthesize DSS observation-log frames from docs/conventions.md, docs/file-formats.md alone, using ERFA.

Conventions used (docs/conventions.md):
  F_T = NED; C_NT = R3(psi); C_LN = R1(pi) = diag(1,-1,-1); g down; g_T = [0,0,1].
  s_S = C_SA C_AL C_LN C_NT C_TF s_F  (C_XY maps F_Y vectors into F_X)
  inclinometer: theta_x = atan2(-g_y, -g_z), theta_y = atan2(g_x, -g_z) (of the sub-sensor-frame g)
  misalignment n_hat = C(r) n_bar, C(r) = expm(-[r]x)
  temperature theta_hat = S*theta_raw*(1+K_S dT) + K_Z dT (rad), inverted here for the raw reading.
  q_si: Hamilton, scalar first, rotation matrix = C_SI.
"""
import math
import numpy as np
import erfa

D2R = math.pi / 180.0
AS2R = D2R / 3600.0
MAS2R = AS2R / 1000.0


def R1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]], float)


def R2(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]], float)


def R3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]], float)


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]], float)


def expm_skew(w):
    """exp([w]x) by Rodrigues."""
    w = np.asarray(w, float)
    th = np.linalg.norm(w)
    K = skew(w)
    if th < 1e-15:
        return np.eye(3) + K
    return np.eye(3) + math.sin(th) / th * K + (1 - math.cos(th)) / th**2 * K @ K


def C_of_r(r):
    return expm_skew(-np.asarray(r, float))


def C_TF(lat, lon):
    sp, cp, sl, cl = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    north = [-sp * cl, -sp * sl, cp]
    east = [-sl, cl, 0.0]
    down = [-cp * cl, -cp * sl, -sp]
    return np.array([north, east, down])


def dcm_to_quat(C):
    """Hamilton quaternion, scalar first, whose rotation matrix (passive convention, as used for
    C_SI 'maps F_I vectors into F_S') equals C.  For a Hamilton q, the standard matrix
    R(q) = [[1-2(y2+z2), 2(xy-wz), 2(xz+wy)], ...] rotates vectors actively.  We return q with
    R(q) == C (the 'rotation matrix' of q is C)."""
    m = C
    tr = np.trace(m)
    if tr > 0:
        S = math.sqrt(tr + 1.0) * 2
        w = 0.25 * S
        x = (m[2, 1] - m[1, 2]) / S
        y = (m[0, 2] - m[2, 0]) / S
        z = (m[1, 0] - m[0, 1]) / S
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        S = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        w = (m[2, 1] - m[1, 2]) / S
        x = 0.25 * S
        y = (m[0, 1] + m[1, 0]) / S
        z = (m[0, 2] + m[2, 0]) / S
    elif m[1, 1] > m[2, 2]:
        S = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        w = (m[0, 2] - m[2, 0]) / S
        x = (m[0, 1] + m[1, 0]) / S
        y = 0.25 * S
        z = (m[1, 2] + m[2, 1]) / S
    else:
        S = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        w = (m[1, 0] - m[0, 1]) / S
        x = (m[0, 2] + m[2, 0]) / S
        y = (m[1, 2] + m[2, 1]) / S
        z = 0.25 * S
    q = np.array([w, x, y, z])
    if q[0] < 0:
        q = -q
    return q / np.linalg.norm(q)


def quat_to_dcm(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def parse_iso(t):
    # "2021-06-01T04:12:00.250Z"
    date, tm = t.rstrip("Z").split("T")
    y, mo, d = [int(v) for v in date.split("-")]
    hh, mm, ss = tm.split(":")
    return y, mo, d, int(hh), int(mm), float(ss)


def fmt_iso(y, mo, d, hh, mm, ss):
    return "%04d-%02d-%02dT%02d:%02d:%06.3fZ" % (y, mo, d, hh, mm, ss)


def add_seconds(t, dt):
    """ISO string + dt seconds (via datetime, POSIX, no leap seconds near our dates)."""
    import datetime
    y, mo, d, hh, mm, ss = parse_iso(t)
    base = datetime.datetime(y, mo, d, hh, mm, int(ss), int(round((ss - int(ss)) * 1e6)))
    n = base + datetime.timedelta(seconds=dt)
    return n.strftime("%Y-%m-%dT%H:%M:%S.") + "%03dZ" % (n.microsecond // 1000)


class Site:
    def __init__(self, lat_deg, lon_deg, h_m=0.0):
        self.lat = lat_deg * D2R
        self.lon = lon_deg * D2R
        self.h = h_m


def frame(t_true, site, psi_deg=30.0, tilt=(0.0, 0.0), c_sa=np.eye(3), nstars=10,
          fov_deg=7.0, seed=1, pm=None, plx=None, eop=None, atm=None, calib=None,
          stamp_offset_s=0.0, with_q=True, orientation=None, star_fields=("ra", "dec", "pmra", "pmdec", "plx"),
          incl_temp_c=20.0, boresight_dir_T=None, stars_override=None):
    """Return (dict for the log line, truth dict).

    t_true: true observation UTC ISO string; line 't' = t_true - stamp_offset_s (delta_t = true - stamped).
    tilt = (a, b) in degrees: C_AL = R1(a) R2(b).
    pm: function(i)->(pmra_masyr (mu_a cos d), pmdec_masyr) or None (zeros)
    plx: function(i)->plx_mas or None
    eop: dict(dut1_s, xp_arcsec, yp_arcsec)
    atm: dict(pressure_hpa, temp_c, rh, wavelength_um) or None (no atmosphere)
    calib: dict(r_x, r_y, S, K_S, K_Z, T_cal_c) used to produce raw readings that the
           *configured* calibration maps back to the truth.
    """
    rng = np.random.default_rng(seed)
    eop = eop or {}
    dut1 = eop.get("dut1_s", 0.0)
    xp = eop.get("xp_arcsec", 0.0) * AS2R
    yp = eop.get("yp_arcsec", 0.0) * AS2R
    atm = atm or {"pressure_hpa": 0.0, "temp_c": 10.0, "rh": 0.0, "wavelength_um": 0.55}
    y, mo, d, hh, mm, ss = parse_iso(t_true)
    u1, u2 = erfa.dtf2d("UTC", y, mo, d, hh, mm, ss)
    a1, a2 = erfa.utctai(u1, u2)
    tt1, tt2 = erfa.taitt(a1, a2)
    ut1, ut2 = erfa.utcut1(u1, u2, dut1)
    C_FI = erfa.c2t06a(tt1, tt2, ut1, ut2, xp, yp)
    Ctf = C_TF(site.lat, site.lon)
    C_NT = R3(psi_deg * D2R)
    C_LN = np.diag([1.0, -1.0, -1.0])
    C_AL = R1(tilt[0] * D2R) @ R2(tilt[1] * D2R)
    c_sa = np.asarray(c_sa, float)
    C_ST = c_sa @ C_AL @ C_LN @ C_NT
    C_SI = C_ST @ Ctf @ C_FI

    stars = []
    truth_stars = []
    for i in range(nstars):
        if stars_override is not None:
            ra, dec = stars_override[i]
        else:
            # direction near the boresight in F_S
            while True:
                x, yy = rng.uniform(-1, 1, 2) * math.tan(fov_deg * D2R)
                if x * x + yy * yy <= math.tan(fov_deg * D2R) ** 2:
                    break
            sS = np.array([x, yy, 1.0])
            sS /= np.linalg.norm(sS)
            sI = C_SI.T @ sS
            ra = math.atan2(sI[1], sI[0]) % (2 * math.pi)
            dec = math.asin(sI[2])
        pmra, pmdec = pm(i) if pm else (0.0, 0.0)
        px = plx(i) if plx else 0.0
        pr = pmra * MAS2R / math.cos(dec)
        pd = pmdec * MAS2R
        aob, zob, hob, dob, rob, eo = erfa.atco13(
            ra, dec, pr, pd, px / 1000.0, 0.0, u1, u2, dut1, site.lon, site.lat, site.h, xp, yp,
            atm["pressure_hpa"], atm["temp_c"], atm["rh"], atm["wavelength_um"])
        el = math.pi / 2 - zob
        sT = np.array([math.cos(el) * math.cos(aob), math.cos(el) * math.sin(aob), -math.sin(el)])
        sS = C_ST @ sT
        sS /= np.linalg.norm(sS)
        rec = {"id": 900000 + i, "v": [float(v) for v in sS]}
        full = {"ra": ra / D2R, "dec": dec / D2R, "pmra": pmra, "pmdec": pmdec, "plx": px}
        for k in star_fields:
            rec[k] = full[k]
        rec["mag"] = 3.0
        stars.append(rec)
        truth_stars.append({"el_rad": el, "sS": sS})

    # gravity
    gA = C_AL @ C_LN @ np.array([0.0, 0.0, 1.0])
    calib = calib or {}
    r_x = calib.get("r_x", [0, 0, 0])
    r_y = calib.get("r_y", [0, 0, 0])
    hx = C_of_r(r_x).T @ gA
    hy = C_of_r(r_y).T @ gA
    th_x = math.atan2(-hx[1], -hx[2])
    th_y = math.atan2(hy[0], -hy[2])
    S = calib.get("S", [1, 1])
    KS = calib.get("K_S", [0, 0])
    KZ = calib.get("K_Z", [0, 0])
    dT = incl_temp_c - calib.get("T_cal_c", 20.0)
    raw = []
    for k, th in enumerate((th_x, th_y)):
        raw.append((th - KZ[k] * dT) / (S[k] * (1 + KS[k] * dT)))
    t_stamp = add_seconds(t_true, -stamp_offset_s) if stamp_offset_s else t_true
    line = {"t": t_stamp, "stars": stars,
            "incl": {"x_deg": raw[0] / D2R, "y_deg": raw[1] / D2R, "temp_c": incl_temp_c}}
    if with_q:
        line["q_si"] = [float(v) for v in dcm_to_quat(C_SI)]
        assert np.allclose(quat_to_dcm(line["q_si"]), C_SI, atol=1e-12)
    if orientation is not None:
        line["orientation"] = orientation
    truth = {"lat_deg": site.lat / D2R, "lon_deg": site.lon / D2R, "psi_deg": psi_deg,
             "gA": gA, "stars": truth_stars, "C_SI": C_SI, "C_FI": C_FI}
    return line, truth


# ---------------------------------------------------------------- geodesy helpers
A_WGS = 6378137.0
F_WGS = 1 / 298.257223563
E2 = F_WGS * (2 - F_WGS)


def radii(lat):
    s = math.sin(lat)
    w = math.sqrt(1 - E2 * s * s)
    N = A_WGS / w
    M = A_WGS * (1 - E2) / w**3
    return M, N


def ne_error_m(lat_deg, lon_deg, lat0_deg, lon0_deg):
    M, N = radii(lat0_deg * D2R)
    dn = M * (lat_deg - lat0_deg) * D2R
    dl = (lon_deg - lon0_deg + 540) % 360 - 180
    de = N * math.cos(lat0_deg * D2R) * dl * D2R
    return dn, de
