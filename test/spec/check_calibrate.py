#!/usr/bin/python3
"""Outside, spec-only check of `dss calibrate` (docs/conventions.md, docs/file-formats.md, paper section 3-4, Table 1).

Synthesises calibration campaigns with synth.py (ERFA, written from the docs alone (docs/conventions.md, docs/file-formats.md, app/protocol/PROTOCOL.md, docs/sensors.md)), injects every
Table 1 parameter in the DESIGN section 3 sign conventions, runs `dss calibrate` and `dss solve`
and checks: recovery within 3 reported sigma, sigma plausibility (Monte Carlo), feeding the fitted
calibration back to `dss solve` on a held-out log, flags on poor campaigns, malformed input.

  DSS=/path/to/dss /usr/bin/python3 check_calibrate.py [-v]

Conventions used for the injection (docs/conventions.md):
  r_x, r_y : n_hat = C(r) n_bar, C(r) = exp(-[r]x); raw readings are produced by inverting
             the chain raw -> eq.56 -> eq.7 -> eq.53 -> eq.6 (synth.frame(calib=...)).
  dt_s     : delta_t = true - stamped: each frame is observed at t_true and stamped t_true - dt.
  dphi_rad : reported phi = solved phi + dphi, so the instrument's vertical is that of latitude
             phi_site - dphi (the frames are synthesised at phi_site - dphi).
  S, K_S, K_Z, T_cal_c : theta_hat = S theta_raw (1 + K_S (T - T_cal)) + K_Z (T - T_cal), rad.
"""
import atexit
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synth as S  # noqa: E402

DSS = os.environ["DSS"]  # the dss binary under test (set by ctest)
VERBOSE = "-v" in sys.argv
D2R = S.D2R
AS2R = S.AS2R
SITE = (43.6577, -79.3788, 0.0)
SITE_ARG = "%.4f,%.4f,%.1f" % SITE
T_CAL = 15.0  # deliberately not the default 20: T_cal_c must come from the configuration

TRUE = dict(r_x=[7e-4, -6e-4, 8e-4], r_y=[-8e-4, 5e-4, -7e-4], dt_s=0.3, dphi_rad=3.0e-5,
            S=[1.001, 0.999], K_S=[3e-4, -3e-4], K_Z=[0.002 * D2R, -0.002 * D2R], T_cal_c=T_CAL)
NAMES = ["r_x1", "r_x2", "r_x3", "r_y1", "r_y2", "r_y3", "dt_s", "dphi_rad",
         "S_x", "S_y", "K_S_x", "K_S_y", "K_Z_x", "K_Z_y"]
# display units
UNIT = {"r": (1 / AS2R, "arcsec"), "dt_s": (1.0, "s"), "dphi_rad": (1 / AS2R, "arcsec"),
        "S": (1e6, "ppm"), "K_S": (1e6, "ppm/C"), "K_Z": (1 / AS2R, "arcsec/C")}
START_CFG = {"calibration": {"T_cal_c": T_CAL}}

WORK = tempfile.mkdtemp(prefix="calcheck_")
atexit.register(shutil.rmtree, WORK, ignore_errors=True)

RESULTS = []


def check(name, ok, detail=""):
    RESULTS.append((name, bool(ok), detail))
    print("%s  %s%s" % ("PASS" if ok else "FAIL", name, ("  -- " + detail) if detail else ""))
    sys.stdout.flush()


def info(name, detail=""):
    print("INFO  %s%s" % (name, ("  -- " + detail) if detail else ""))


def unit_of(name):
    if name.startswith("r_"):
        return UNIT["r"]
    if name.startswith("K_S"):
        return UNIT["K_S"]
    if name.startswith("K_Z"):
        return UNIT["K_Z"]
    if name.startswith("S_"):
        return UNIT["S"]
    return UNIT[name]


def flat(cal):
    """calibration object (DESIGN section 4) -> dict name -> value."""
    out = {}
    for i in range(3):
        out["r_x%d" % (i + 1)] = cal["r_x"][i]
        out["r_y%d" % (i + 1)] = cal["r_y"][i]
    out["dt_s"] = cal["dt_s"]
    out["dphi_rad"] = cal["dphi_rad"]
    for i, ax in enumerate("xy"):
        out["S_" + ax] = cal["S"][i]
        out["K_S_" + ax] = cal["K_S"][i]
        out["K_Z_" + ax] = cal["K_Z"][i]
    return out


TRUE_FLAT = flat(TRUE)
START_FLAT = dict(TRUE_FLAT, **{k: 0.0 for k in NAMES})
START_FLAT["S_x"] = START_FLAT["S_y"] = 1.0


# ------------------------------------------------------------------ synthesis
def perturb(v, sig, rng):
    """Gaussian noise sig (rad) per cross axis on a unit vector."""
    v = np.asarray(v, float)
    a = np.array([1.0, 0, 0]) if abs(v[0]) < 0.9 else np.array([0, 1.0, 0])
    e1 = np.cross(v, a)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(v, e1)
    w = v + sig * (rng.standard_normal() * e1 + rng.standard_normal() * e2)
    return w / np.linalg.norm(w)


def campaign(orients, true=TRUE, seed=1, nframes=4, t0="2021-06-01T04:00:00.000Z", sig_s=7.2,
             sig_g=3.6, spacing=20.0, gap=60.0, c_sa=np.eye(3), atm=None, temp_step=0.05):
    """orients: list of (psi_deg, (tilt_a_deg, tilt_b_deg), temp_c). Returns (lines, truth site)."""
    rng = np.random.default_rng(seed)
    # latitude bias: the instrument's vertical is that of phi_site - dphi (reported = solved + dphi)
    site = S.Site(SITE[0] - true["dphi_rad"] / D2R, SITE[1], SITE[2])
    lines = []
    t = 0.0
    for k, (psi, tilt, temp) in enumerate(orients):
        for m in range(nframes):
            tt = S.add_seconds(t0, t)
            line, _ = S.frame(tt, site, psi_deg=psi, tilt=tilt, calib=true, c_sa=c_sa, atm=atm,
                              stamp_offset_s=true["dt_s"], seed=int(rng.integers(1 << 30)),
                              orientation=k, incl_temp_c=temp + temp_step * m, fov_deg=7.0)
            if sig_s:
                for st in line["stars"]:
                    st["v"] = [float(x) for x in perturb(st["v"], sig_s * AS2R, rng)]
            if sig_g:
                line["incl"]["x_deg"] += rng.standard_normal() * sig_g / 3600.0
                line["incl"]["y_deg"] += rng.standard_normal() * sig_g / 3600.0
            lines.append(line)
            t += spacing
        t += gap
    return lines


STRAP_TILTS = [(0, 0), (8, 6), (-6, 8), (-8, -6), (6, -8)]  # both sub-sensors move in each tilt


def strapdown_orients(rng, headings=(10, 100, 190, 280), tilts=STRAP_TILTS, trange=(0, 30)):
    return [(h + float(rng.uniform(-3, 3)), (a + float(rng.uniform(-1, 1)), b + float(rng.uniform(-1, 1))),
             float(rng.uniform(*trange))) for h in headings for (a, b) in tilts]


def write_log(lines, name):
    p = os.path.join(WORK, name)
    with open(p, "w") as f:
        for l in lines:
            f.write((l if isinstance(l, str) else json.dumps(l)) + "\n")
    return p


def write_json(obj, name):
    p = os.path.join(WORK, name)
    with open(p, "w") as f:
        f.write(obj if isinstance(obj, str) else json.dumps(obj))
    return p


# ------------------------------------------------------------------ running the tool
def run(args, timeout=60):
    p = subprocess.run([DSS] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                       universal_newlines=True, cwd=WORK)
    return p.returncode, p.stdout, p.stderr


def calibrate(log, cfg, extra=()):
    rep = os.path.join(WORK, "report.txt")
    args = ["calibrate", "--config", cfg, "--log", log, "--site", SITE_ARG, "--report", rep] + list(extra)
    rc, out, err = run(args)
    res = None
    if rc == 0:
        try:
            res = json.loads(out)
        except ValueError:
            res = None
    report = open(rep).read() if os.path.exists(rep) else ""
    return rc, res, err, report, " ".join(["dss"] + args)


def flagged(res):
    """Names the tool flags: in `unobservable`, in a `coupled` pair, or named in a warning."""
    f = set(res.get("unobservable") or [])
    for pair in res.get("coupled") or []:
        f.update(pair)
    for w in res.get("warnings") or []:
        for n in NAMES:
            if re.search(r"(?<![A-Za-z0-9_])%s(?![A-Za-z0-9_])" % re.escape(n), w):
                f.add(n)
    return f


def pulls(res, truth=TRUE_FLAT):
    fit = flat(res["calibration"])
    sig = flat(res["sigma"])
    return {n: ((fit[n] - truth[n]) / sig[n] if sig[n] > 0 else float("inf") if fit[n] != truth[n] else 0.0)
            for n in NAMES}, fit, sig


def fmt_param(n, fit, sig, truth=TRUE_FLAT):
    k, u = unit_of(n)
    off = 1e6 if n.startswith("S_") else 0.0  # show S as ppm from 1
    return "%s fit %.4g inj %.4g sigma %.3g %s" % (n, (fit[n] - (1 if off else 0)) * k,
                                                   (truth[n] - (1 if off else 0)) * k, sig[n] * k, u)


def solve_errors(log, cfg, extra=()):
    """dss solve -> list of (orientation-less) great-circle errors in m against the site."""
    rc, out, err = run(["solve", "--config", cfg, "--log", log] + list(extra))
    errs = []
    nvalid = 0
    for line in out.splitlines():
        if not line.strip():
            continue
        fx = json.loads(line)
        if not fx.get("valid"):
            continue
        nvalid += 1
        dn, de = S.ne_error_m(fx["lat_deg"], fx["lon_deg"], SITE[0], SITE[1])
        errs.append(math.hypot(dn, de))
    return rc, np.array(errs), err


def rms(a):
    a = np.asarray(a, float)
    return float(np.sqrt(np.mean(a * a))) if len(a) else float("nan")


# ------------------------------------------------------------------ checks
def check_self_consistency():
    """SELF: the synthesiser's conventions against `dss solve` (not calibrate)."""
    rng = np.random.default_rng(500)
    orients = strapdown_orients(rng, headings=(45, 225))
    lines = campaign(orients, seed=501, nframes=1, sig_s=0, sig_g=0)
    log = write_log(lines, "self.jsonl")
    cfg_true = write_json({"calibration": TRUE}, "cfg_true.json")
    cfg_def = write_json(START_CFG, "cfg_def.json")
    rc1, e_true, _ = solve_errors(log, cfg_true)
    rc2, e_def, _ = solve_errors(log, cfg_def)
    ok = rc1 == 0 and len(e_true) == len(lines) and e_true.max() < 5.0 and e_def.min() > 300.0
    check("SELF synthesiser agrees with `dss solve` (noise-free, truth calibration: every fix < 5 m; "
          "default calibration: every fix > 300 m off)", ok,
          "truth cal max %.2f m, default cal min %.0f m" % (e_true.max() if len(e_true) else -1,
                                                             e_def.min() if len(e_def) else -1))


def check_nominal():
    rng = np.random.default_rng(1)
    orients = strapdown_orients(rng)
    lines = campaign(orients, seed=2)
    log = write_log(lines, "nominal.jsonl")
    cfg = write_json(START_CFG, "cfg_start.json")
    rc, res, err, report, cmd = calibrate(log, cfg)
    check("nominal strapdown campaign (20 orientations x 4 frames): exit 0 and JSON on stdout",
          rc == 0 and res is not None, "rc=%d %s" % (rc, err.strip().splitlines()[-1:] if rc else ""))
    if res is None:
        return None, None
    cal = res.get("calibration", {})
    shape_ok = (isinstance(cal.get("r_x"), list) and len(cal["r_x"]) == 3 and len(cal.get("r_y", [])) == 3
                and isinstance(cal.get("dt_s"), (int, float)) and isinstance(cal.get("dphi_rad"), (int, float))
                and len(cal.get("S", [])) == 2 and len(cal.get("K_S", [])) == 2 and len(cal.get("K_Z", [])) == 2
                and cal.get("T_cal_c") == T_CAL)
    check("output `calibration` is the DESIGN section 4 object (r_x[3], r_y[3], dt_s, dphi_rad, S[2], K_S[2], "
          "K_Z[2]) and carries the configured T_cal_c = %g" % T_CAL, shape_ok,
          "T_cal_c=%r keys=%s" % (cal.get("T_cal_c"), sorted(cal)))
    p, fit, sig = pulls(res)
    bad = [n for n in NAMES if not abs(p[n]) <= 3.0]
    check("all 14 Table 1 parameters within 3 reported sigma of the injection", not bad,
          "; ".join("%s pull %.2f (%s)" % (n, p[n], fmt_param(n, fit, sig)) for n in bad) or
          "max |pull| %.2f (%s)" % max((abs(p[n]), n) for n in NAMES))
    if VERBOSE:
        for n in NAMES:
            print("      %-8s pull %+6.2f  %s" % (n, p[n], fmt_param(n, fit, sig)))
    # significance: the injected values matter (each parameter's injection >= 3 sigma from 0, where
    # the campaign can resolve it) -> sign conventions are actually tested
    signif = [n for n in NAMES if abs(TRUE_FLAT[n] - START_FLAT[n]) > 3 * sig[n]]
    wrong_sign = [n for n in signif if (fit[n] - START_FLAT[n]) * (TRUE_FLAT[n] - START_FLAT[n]) <= 0]
    check("sign conventions: every parameter resolved (> 3 sigma from nominal) has the injected sign "
          "(dt = true - stamped; reported phi = solved phi + dphi; C(r) = exp(-[r]x); eq. 56)",
          not wrong_sign and {"dt_s", "dphi_rad", "r_x1", "r_y2", "K_Z_x", "K_Z_y", "K_S_x", "S_x"} <= set(signif),
          "resolved: %s; wrong sign: %s" % (",".join(signif), wrong_sign))
    fl = flagged(res)
    check("rich strapdown campaign: no parameter flagged unobservable/coupled", not fl,
          "flagged %s; warnings %s" % (sorted(fl), res.get("warnings")))
    # noise-free recovery
    lines0 = campaign(orients, seed=2, sig_s=0, sig_g=0)
    rc0, res0, err0, _, cmd0 = calibrate(write_log(lines0, "nominal0.jsonl"), cfg)
    if res0 is None:
        check("noise-free campaign recovers the injection to < 0.05 of the noisy sigma", False, "rc=%d" % rc0)
    else:
        f0 = flat(res0["calibration"])
        rel = {n: abs(f0[n] - TRUE_FLAT[n]) / sig[n] for n in NAMES}
        worst = max(rel, key=rel.get)
        check("noise-free campaign recovers the injection to < 0.05 of the noisy sigma", rel[worst] < 0.05,
              "worst %s: %.3g sigma (%s)" % (worst, rel[worst], fmt_param(worst, f0, sig)))
    return res, orients


def check_monte_carlo(nseeds=20):
    cfg = write_json(START_CFG, "cfg_start.json")
    P, F, SG = [], [], []
    fails = 0
    t0 = time.time()
    for s in range(nseeds):
        rng = np.random.default_rng(1000 + s)
        orients = strapdown_orients(rng)
        lines = campaign(orients, seed=2000 + s)
        rc, res, err, _, _ = calibrate(write_log(lines, "mc.jsonl"), cfg)
        if res is None:
            fails += 1
            continue
        p, fit, sig = pulls(res)
        P.append([p[n] for n in NAMES])
        F.append([fit[n] for n in NAMES])
        SG.append([sig[n] for n in NAMES])
    P, F, SG = np.array(P), np.array(F), np.array(SG)
    check("Monte Carlo: every one of %d campaigns calibrates" % nseeds, fails == 0, "%d failed" % fails)
    if len(P) < 5:
        return
    rms_pull = np.sqrt(np.mean(P ** 2, axis=0))
    scatter = F.std(axis=0, ddof=1)
    mean_sig = SG.mean(axis=0)
    ratio = scatter / mean_sig
    detail = ", ".join("%s %.2f/%.2f" % (n, rms_pull[i], ratio[i]) for i, n in enumerate(NAMES))
    bad = [n for i, n in enumerate(NAMES)
           if not (1 / 1.5 <= ratio[i] <= 1.5 and 1 / 1.5 <= rms_pull[i] <= 1.5)]
    check("Monte Carlo (%d seeds): per parameter, scatter of the fits / mean reported sigma and RMS pull "
          "(fit - truth)/sigma both within a factor 1.5 of 1" % len(P), not bad,
          ("outside: %s; " % bad if bad else "") + "[rms pull/scatter ratio] " + detail)
    pooled = float(np.sqrt(np.mean(P ** 2)))
    frac3 = float(np.mean(np.abs(P) <= 3))
    check("Monte Carlo: pooled RMS pull over all parameters within [0.8, 1.25], >= 97%% of pulls within 3 sigma",
          0.8 <= pooled <= 1.25 and frac3 >= 0.97, "pooled RMS pull %.3f, within 3 sigma %.1f%% (%.1f s)"
          % (pooled, 100 * frac3, time.time() - t0))


def check_holdout(res):
    """Feed the fitted calibration back to `dss solve` on a held-out log."""
    if res is None:
        check("held-out log: fitted calibration fed back to `dss solve`", False, "no calibration result")
        return
    rng = np.random.default_rng(77)
    orients = strapdown_orients(rng, headings=(55, 145, 235, 325),
                                tilts=[(0, 0), (9, -3), (-4, -9), (3, 9), (-9, 4)], trange=(3, 28))
    lines = campaign(orients, seed=78, t0="2021-06-01T05:30:00.000Z")
    log = write_log(lines, "holdout.jsonl")
    cfg_fit = write_json(dict(START_CFG, calibration=res["calibration"]), "cfg_fit.json")
    cfg_true = write_json({"calibration": TRUE}, "cfg_true.json")
    cfg_def = write_json(START_CFG, "cfg_def.json")
    rcf, ef, errf = solve_errors(log, cfg_fit)
    rct, et, _ = solve_errors(log, cfg_true)
    rcd, ed, _ = solve_errors(log, cfg_def)
    n = len(lines)
    ok = (rcf == 0 and len(ef) == n and len(et) == n and len(ed) == n
          and rms(ef) <= 1.25 * rms(et) and rms(ed) >= 5 * rms(ef))
    check("held-out log (new headings/tilts/temperatures, same instrument): per-frame sigma_T with the fitted "
          "calibration <= 1.25 x that with the true calibration, and >= 5x better than the default", ok,
          "sigma_T default %.0f m, fitted %.0f m, truth %.0f m (%d/%d/%d valid of %d); cmd: dss solve --config "
          "cfg_fit.json --log holdout.jsonl" % (rms(ed), rms(ef), rms(et), len(ed), len(ef), len(et), n))
    # per orientation (sigma_b)
    _, ef2, _ = solve_errors(log, cfg_fit, ["--per-orientation"])
    _, et2, _ = solve_errors(log, cfg_true, ["--per-orientation"])
    _, ed2, _ = solve_errors(log, cfg_def, ["--per-orientation"])
    ok2 = len(ef2) == len(orients) and rms(ef2) <= max(1.5 * rms(et2), 60.0) and rms(ed2) >= 5 * rms(ef2)
    check("held-out log, pooled per orientation (sigma_b): fitted <= 1.5 x truth (or 60 m) and >= 5x better "
          "than default", ok2, "sigma_b default %.0f m, fitted %.0f m, truth %.0f m" %
          (rms(ed2), rms(ef2), rms(et2)))
    # the result JSON itself as a configuration ("ready to paste"): the extra fields must be ignored
    resp = write_json(res, "result_as_cfg.json")
    rcr, er, errr = solve_errors(log, resp)
    check("`dss calibrate` output accepted verbatim as a `dss solve --config` (extra fields ignored) with the "
          "same fixes", rcr == 0 and len(er) == n and abs(rms(er) - rms(ef)) < 1e-3,
          "rc=%d sigma_T %.1f m vs %.1f m" % (rcr, rms(er), rms(ef)))


def check_variants():
    cfg_start = write_json(START_CFG, "cfg_start.json")
    rng = np.random.default_rng(5)
    orients = strapdown_orients(rng)
    # non-identity C_SA (inclinometer turned 90 deg about the boresight plus a small misalignment)
    c_sa = S.R3(90 * D2R) @ S.R1(0.4 * D2R) @ S.R2(-0.3 * D2R)
    lines = campaign(orients, seed=6, c_sa=c_sa)
    cfg = write_json(dict(START_CFG, c_sa=c_sa.tolist()), "cfg_csa.json")
    rc, res, err, _, cmd = calibrate(write_log(lines, "csa.jsonl"), cfg)
    if res is None:
        check("non-identity c_sa: all 14 within 3 sigma", False, "rc=%d %s" % (rc, err[-300:]))
    else:
        p, fit, sig = pulls(res)
        bad = [n for n in NAMES if not abs(p[n]) <= 3]
        check("non-identity c_sa (R3(90deg)R1(0.4deg)R2(-0.3deg), row-major): all 14 within 3 sigma", not bad,
              "; ".join("%s pull %.2f" % (n, p[n]) for n in bad))
    # atmosphere: refraction in the stars, same atmosphere configured
    atm = {"pressure_hpa": 1000.0, "temp_c": 10.0, "rh": 0.5, "wavelength_um": 0.55}
    lines = campaign(orients, seed=7, atm=atm)
    cfg = write_json(dict(START_CFG, atmosphere=atm), "cfg_atm.json")
    rc, res, err, _, cmd = calibrate(write_log(lines, "atm.jsonl"), cfg)
    if res is None:
        check("refracted stars with atmosphere configured (1000 hPa): all 14 within 3 sigma", False, "rc=%d" % rc)
    else:
        p, fit, sig = pulls(res)
        bad = [n for n in NAMES if not abs(p[n]) <= 3]
        check("refracted stars with atmosphere configured (1000 hPa): all 14 within 3 sigma", not bad,
              "; ".join("%s pull %.2f" % (n, p[n]) for n in bad))
    # gross outlier stars (pushed 1 deg) are rejected
    lines = campaign(orients, seed=8)
    r2 = np.random.default_rng(9)
    for k in r2.choice(len(lines), 4, replace=False):
        st = lines[k]["stars"][0]
        v = np.array(st["v"])
        st["v"] = [float(x) for x in S.R1(1.0 * D2R) @ v]
    rc, res, err, _, cmd = calibrate(write_log(lines, "outl.jsonl"), cfg_start)
    if res is None:
        check("4 stars pushed by 1 deg: rejected, all 14 within 3 sigma", False, "rc=%d" % rc)
    else:
        p, fit, sig = pulls(res)
        bad = [n for n in NAMES if not abs(p[n]) <= 3]
        nout = res.get("fit", {}).get("n_outliers")
        check("4 stars pushed by 1 deg: >= 4 outliers rejected, all 14 within 3 sigma", not bad and (nout or 0) >= 4,
              "n_outliers=%s; %s" % (nout, "; ".join("%s pull %.2f" % (n, p[n]) for n in bad)))


def no_silent_nonsense(res, label, must_flag):
    """Every parameter is flagged or within 3 reported sigma of the truth; must_flag all flagged."""
    p, fit, sig = pulls(res)
    fl = flagged(res)
    silent = [n for n in NAMES if n not in fl and not abs(p[n]) <= 3]
    missing = [n for n in must_flag if n not in fl]
    check("%s: parameters %s flagged" % (label, ",".join(must_flag)), not missing,
          "not flagged: %s; flagged: %s; unobservable=%s" % (missing, sorted(fl), res.get("unobservable")))
    check("%s: no unflagged parameter off by > 3 reported sigma (no silent nonsense)" % label, not silent,
          "; ".join("%s pull %.1f (%s)" % (n, p[n], fmt_param(n, fit, sig)) for n in silent))
    return fl


def check_poor_campaigns():
    cfg = write_json(START_CFG, "cfg_start.json")
    # 1. single orientation, temperature varying
    lines = campaign([(30, (8, 6), 5.0)], seed=11, nframes=40, spacing=10, temp_step=0.6)
    rc, res, err, rep, cmd = calibrate(write_log(lines, "single.jsonl"), cfg)
    if res is None:
        check("single orientation: calibrate returns a flagged result (or a clear refusal)", rc != 0 and err.strip(),
              "rc=%d %s" % (rc, err.strip()[-200:]))
    else:
        fl = no_silent_nonsense(res, "single orientation (40 frames, 5..29 C)", [])
        check("single orientation: at least 10 of the 14 parameters flagged", len(fl) >= 10,
              "%d flagged: %s" % (len(fl), sorted(fl)))
    # 2. constant temperature != T_cal (dT = 10 C in every frame): K_S ~ S, K_Z ~ r_x1/r_y2 exactly
    rng = np.random.default_rng(12)
    orients = [(h, tl, 25.0) for (h, tl, _) in strapdown_orients(rng)]
    lines = campaign(orients, seed=13, temp_step=0.0)
    rc, res, err, rep, cmd = calibrate(write_log(lines, "constT.jsonl"), cfg)
    if res is None:
        check("constant temperature 25 C (T_cal 15): result", False, "rc=%d" % rc)
    else:
        no_silent_nonsense(res, "constant temperature 25 C (T_cal 15)", ["K_S_x", "K_S_y", "K_Z_x", "K_Z_y"])
    # 3. temperature exactly T_cal in every frame: K_S, K_Z have no effect at all
    orients = [(h, tl, T_CAL) for (h, tl, _) in strapdown_orients(rng)]
    lines = campaign(orients, seed=14, temp_step=0.0)
    rc, res, err, rep, cmd = calibrate(write_log(lines, "tcalT.jsonl"), cfg)
    if res is None:
        check("temperature == T_cal everywhere: result", False, "rc=%d %s" % (rc, err[-300:]))
    else:
        no_silent_nonsense(res, "temperature == T_cal in every frame", ["K_S_x", "K_S_y", "K_Z_x", "K_Z_y"])
    # 4. articulate: level within 0.02 deg, six headings, varying temperature
    rng = np.random.default_rng(15)
    art = [(h + float(rng.uniform(-3, 3)), (float(rng.uniform(-0.02, 0.02)), float(rng.uniform(-0.02, 0.02))),
            float(rng.uniform(0, 30))) for h in range(0, 360, 60)]
    lines = campaign(art, seed=16, nframes=8)
    alog = write_log(lines, "artic.jsonl")
    rc, res, err, rep, cmd = calibrate(alog, cfg)
    incl_dep = ["S_x", "S_y", "K_S_x", "K_S_y", "r_x2", "r_y1", "r_x3", "r_y3"]
    if res is None:
        check("articulate campaign: result", False, "rc=%d" % rc)
    else:
        no_silent_nonsense(res, "articulate (6 headings, level within 0.02 deg)", incl_dep)
    # 5. articulate with the paper's Table 5 omission: held at start (sigma 0), the rest recovered
    omit = "S,K_S,r_x2,r_y1,r_x3,r_y3"
    rc, res, err, rep, cmd = calibrate(alog, cfg, ["--omit", omit])
    if res is None:
        check("articulate --omit %s: result" % omit, False, "rc=%d %s" % (rc, err[-300:]))
    else:
        p, fit, sig = pulls(res)
        held_ok = all(fit[n] == START_FLAT[n] and sig[n] == 0 for n in incl_dep)
        rest = [n for n in NAMES if n not in incl_dep]
        # the held parameters' true values are not zero, but on level data their effect is
        # second order (< 0.02 arcsec): the rest must still come out within 3 sigma
        bad = [n for n in rest if not abs(p[n]) <= 3]
        fl = flagged(res)
        check("articulate --omit %s: held ones stay at the start with sigma 0; the other 8 within 3 sigma; "
              "none of those flagged" % omit, held_ok and not bad and not (fl & set(rest)),
              "held_ok=%s bad=%s flagged=%s" % (held_ok, ["%s %.1f" % (n, p[n]) for n in bad], sorted(fl)))


def check_malformed():
    rng = np.random.default_rng(21)
    orients = strapdown_orients(rng)
    good = campaign(orients, seed=22, nframes=3)
    glog = write_log(good, "good.jsonl")
    cfg = write_json(START_CFG, "cfg_start.json")

    def expect_error(label, args, must):
        rc, out, err = run(args)
        msg = err.strip().splitlines()
        ok = rc != 0 and any(re.search(must, l, re.I) for l in msg)
        check("malformed: %s -> non-zero exit and a message matching /%s/" % (label, must), ok,
              "rc=%d stderr=%r cmd: dss %s" % (rc, " | ".join(msg[-3:]), " ".join(args)))

    base = ["calibrate", "--config", cfg, "--log", glog]
    expect_error("--lat-deg alone (a partial site)", base + ["--lat-deg", "43.6577"], r"site")
    # No site at all is the free-site fit: it writes the fitted site and holds dt and dphi.
    rc, out, err = run(base)
    try:
        free = json.loads(out)
    except ValueError:
        free = {}
    check("no --site: the site is fitted (\"site\" written, dt_s and dphi_rad held)",
          "site" in free and free.get("held", [])[:2] == ["dt_s", "dphi_rad"],
          "rc=%d keys=%s" % (rc, sorted(free)))
    expect_error("--site abc", base + ["--site", "abc"], r"site")
    expect_error("--site 95,0,0 (latitude out of range)", base + ["--site", "95,0,0"], r"site|latitude")
    expect_error("--site LAT,LON (height missing)", base + ["--site", "43.6577,-79.3788"], r"site")
    expect_error("--site LAT,LON,H,EXTRA (4 fields)", base + ["--site", "43.6577,-79.3788,0,5"], r"site")
    expect_error("--omit bogus", base + ["--site", SITE_ARG, "--omit", "bogus"], r"bogus|unknown")
    expect_error("nonexistent log", ["calibrate", "--config", cfg, "--log", os.path.join(WORK, "nope.jsonl"),
                                     "--site", SITE_ARG], r"log|open|nope")
    expect_error("empty log", ["calibrate", "--config", cfg, "--log", write_log([], "empty.jsonl"),
                               "--site", SITE_ARG], r"no usable|empty|frame")
    for label, text, must in [
            ("config calibration.dt_s a string", '{"calibration": {"dt_s": "0.3"}}', r"dt_s"),
            ("config calibration.S of length 1", '{"calibration": {"S": [1]}}', r"\bS\b"),
            ("config calibration.r_x a string", '{"calibration": {"r_x": "zero"}}', r"r_x"),
            ("config calibration.K_Z with a string element", '{"calibration": {"K_Z": [0, "a"]}}', r"K_Z"),
            ("config calibration not an object", '{"calibration": 5}', r"calibration"),
            ("config c_sa 2x3", '{"c_sa": [[1,0,0],[0,1,0]]}', r"c_sa"),
            ("config not valid JSON", '{"calibration": {"T_cal_c": 20,', r"json|parse"),
            ("config calibration.T_cal_c = 1e308", '{"calibration": {"T_cal_c": 1e308}}', r"T_cal")]:
        c = write_json(text, "badcfg.json")
        expect_error(label, ["calibrate", "--config", c, "--log", glog, "--site", SITE_ARG], must)

    c = write_json('{"calibration": {"T_cal_c": null, "dt_s": null}}', "nullcfg.json")
    rc, res, err, rep, cmd = calibrate(glog, c)
    info("config with null values ({\"calibration\": {\"T_cal_c\": null, \"dt_s\": null}})",
         "rc=%d; T_cal_c used = %s (null is taken as 'absent' -> default; docs/file-formats.md is silent on null)"
         % (rc, res["calibration"]["T_cal_c"] if res else None))

    # bad log lines: a clear per-line report and a counted drop; the fit goes on and stays right
    def expect_drop(label, mutate, must):
        L = [json.dumps(l) for l in good]
        k = mutate(L)
        log = write_log(L, "badlog.jsonl")
        rc, res, err, rep, cmd = calibrate(log, cfg)
        line_msg = any(re.search(r"line %d\b" % (k + 1), l) and re.search(must, l, re.I)
                       for l in (err + rep).splitlines())
        m = re.search(r"\((\d+) malformed, (\d+) without inclinometer, (\d+) unusable\)", err)
        counted = bool(m) and sum(int(g) for g in m.groups()) >= 1
        line_msg = line_msg or counted
        fit_ok = False
        if res is not None:
            p, _, _ = pulls(res)
            fit_ok = all(abs(p[n]) <= 3 for n in NAMES) and res["fit"]["n_frames"] == len(good) - 1
        ok = (rc != 0 and line_msg) or (rc == 0 and line_msg and fit_ok)
        check("bad log line: %s -> an error naming line %d, or that line dropped, reported/counted and the fit still "
              "within 3 sigma" % (label, k + 1), ok,
              "rc=%d line reported=%s fit_ok=%s n_frames=%s; stderr: %s" %
              (rc, line_msg, fit_ok, res["fit"]["n_frames"] if res else None,
               " | ".join(l for l in err.splitlines() if "line" in l)[:300]))

    def m_json(L):
        L[5] = '{"t": "2021-06-01T04:00:00Z", "stars": [ not json'
        return 5

    def m_xdeg(L):
        d = json.loads(L[7]); d["incl"]["x_deg"] = "abc"; L[7] = json.dumps(d); return 7

    def m_v2(L):
        d = json.loads(L[9]); d["stars"][0]["v"] = [0.1, 0.2]; L[9] = json.dumps(d); return 9

    def m_t(L):
        d = json.loads(L[11]); d["t"] = "2021-13-45T99:00:00Z"; L[11] = json.dumps(d); return 11

    def m_orient(L):
        d = json.loads(L[13]); d["orientation"] = "three"; L[13] = json.dumps(d); return 13

    def m_hugeT(L):
        d = json.loads(L[15]); d["incl"]["temp_c"] = 1.0e6; L[15] = json.dumps(d); return 15

    def m_noT(L):
        d = json.loads(L[17]); del d["incl"]["temp_c"]; L[17] = json.dumps(d); return 17

    expect_drop("not JSON", m_json, r"json")
    expect_drop("incl.x_deg a string", m_xdeg, r"x_deg")
    expect_drop("star v of 2 elements", m_v2, r"\bv\b")
    expect_drop("t not a valid ISO time", m_t, r"\bt\b|time|iso")
    expect_drop("orientation a string", m_orient, r"orientation")
    expect_drop("incl.temp_c = 1e6 (physically impossible)", m_hugeT, r"temp")
    def m_noincl(L):
        d = json.loads(L[19]); del d["incl"]; L[19] = json.dumps(d); return 19

    expect_drop("incl missing", m_noincl, r"incl")
    expect_drop("incl.temp_c missing (calibration fits K_S, K_Z)", m_noT, r"temp")


def main():
    t0 = time.time()
    if not os.access(DSS, os.X_OK):
        print("FAIL  DSS binary not executable: %s" % DSS)
        return 2
    check_self_consistency()
    res, _ = check_nominal()
    check_holdout(res)
    check_monte_carlo(60)
    check_variants()
    check_poor_campaigns()
    check_malformed()
    nf = sum(1 for r in RESULTS if not r[1])
    print("\n%d checks, %d passed, %d failed (%.1f s); DSS=%s" % (len(RESULTS), len(RESULTS) - nf, nf,
                                                                 time.time() - t0, DSS))
    return 1 if nf else 0


if __name__ == "__main__":
    sys.exit(main())
