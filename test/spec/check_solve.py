#!/usr/bin/python3
"""Conformance checks for `dss solve` against docs/conventions.md, docs/file-formats.md (spec only)."""
import atexit, shutil, tempfile
import json, math, os, subprocess, sys
import numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from synth import *

DSS = os.environ['DSS']  # the dss binary under test (set by ctest)
WD = tempfile.mkdtemp(prefix='dss-spec-')
atexit.register(shutil.rmtree, WD, True)
os.makedirs(WD, exist_ok=True)
LAT0, LON0 = 43.6577, -79.3788
SITE = Site(LAT0, LON0)
T0 = "2021-06-01T04:12:00.250Z"
RESULTS = []
TOL_M = 3.0

FULL_CFG_TEXT = '''{"c_sa": [[1,0,0],[0,1,0],[0,0,1]],
 "deflection": {"xi_arcsec": 0, "eta_arcsec": 0},
 "calibration": {"r_x": [0,0,0], "r_y": [0,0,0], "dt_s": 0, "dphi_rad": 0,
                 "S": [1,1], "K_S": [0,0], "K_Z": [0,0], "T_cal_c": 20},
 "eop": {"dut1_s": 0, "xp_arcsec": 0, "yp_arcsec": 0, "dx_mas": 0, "dy_mas": 0},
 "atmosphere": {"pressure_hpa": 0, "temp_c": 10, "rh": 0.0, "wavelength_um": 0.55},
 "noise": {"sigma_star_arcsec": 7.2, "sigma_incl_arcsec": 3.6},
 "body": "earth"}
'''


def check(name, ok, detail=""):
    RESULTS.append((name, bool(ok), detail))
    print(("PASS " if ok else "FAIL ") + name + ("  -- " + detail if detail else ""), flush=True)


def write_log(name, lines):
    p = os.path.join(WD, name)
    with open(p, 'w') as f:
        for l in lines:
            f.write(l if isinstance(l, str) else json.dumps(l))
            f.write('\n')
    return p


def write_cfg(name, cfg):
    p = os.path.join(WD, name)
    with open(p, 'w') as f:
        f.write(cfg if isinstance(cfg, str) else json.dumps(cfg))
    return p


def solve(logp, cfgp=None, args=()):
    cmd = [DSS, 'solve', '--log', logp] + (['--config', cfgp] if cfgp else []) + list(args)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    fixes = []
    bad_json = []
    for l in p.stdout.splitlines():
        if not l.strip():
            continue
        try:
            fixes.append(json.loads(l))
        except Exception:
            bad_json.append(l)
    return fixes, p, ' '.join(cmd), bad_json


def frames(n=4, **kw):
    out, truths = [], []
    psi0 = kw.pop('psi_deg', 30.0)
    dpsi = kw.pop('dpsi', 40.0)
    for k in range(n):
        ln, tr = frame(add_seconds(T0, 0.5 * k), kw.pop('site', SITE) if False else kw.get('site', SITE),
                       psi_deg=psi0 + dpsi * k, seed=kw.get('seed', 1) + k,
                       **{a: b for a, b in kw.items() if a not in ('site', 'seed')})
        out.append(ln)
        truths.append(tr)
    return out, truths


def site_check(name, fixes, p, cmd, lat0=LAT0, lon0=LON0, exp_dn=0.0, exp_de=0.0, tol=TOL_M, nexp=None):
    if p.returncode != 0 and not fixes:
        check(name, False, "rc=%d cmd=%s stderr=%s" % (p.returncode, cmd, p.stderr.strip()[:500]))
        return
    errs = []
    ok = True
    for f in fixes:
        if not f.get('valid'):
            ok = False
            errs.append('invalid: %s' % f.get('error'))
            continue
        dn, de = ne_error_m(f['lat_deg'], f['lon_deg'], lat0, lon0)
        errs.append('dN=%.3f dE=%.3f' % (dn, de))
        if abs(dn - exp_dn) > tol or abs(de - exp_de) > tol:
            ok = False
    if nexp is not None and len(fixes) != nexp:
        ok = False
        errs.append('n_fixes=%d expected %d' % (len(fixes), nexp))
    check(name, ok and len(fixes) > 0, 'expected dN=%.1f dE=%.1f; got %s' % (exp_dn, exp_de, '; '.join(errs)))


# ------------------------------------------------------------------------------------------------
def main():
    # S1: level, identity c_sa, empty config {}
    ls, trs = frames(4, orientation=1)
    logp = write_log('s1.jsonl', ls)
    cfg_empty = write_cfg('cfg_empty.json', '{}')
    f, p, cmd, bj = solve(logp, cfg_empty)
    site_check('S1 level, c_sa=I, config {} (all defaults), ra/dec/pmra/pmdec/plx given', f, p, cmd, nexp=4)
    # S1b: no --config at all
    f, p, cmd, bj = solve(logp)
    site_check('S1b same log, no --config (defaults)', f, p, cmd, nexp=4)
    # S2: full spec configuration verbatim
    cfg_full = write_cfg('cfg_full.json', FULL_CFG_TEXT)
    f, p, cmd, bj = solve(logp, cfg_full)
    site_check('S2 full configuration JSON copied verbatim from DESIGN §4', f, p, cmd, nexp=4)
    # S3: partial configs
    cfg_p1 = write_cfg('cfg_partial1.json', {"noise": {"sigma_star_arcsec": 7.2}})
    f, p, cmd, bj = solve(logp, cfg_p1)
    site_check('S3a partial config {"noise":{"sigma_star_arcsec":7.2}} (nested partial)', f, p, cmd, nexp=4)
    cfg_p2 = write_cfg('cfg_partial2.json', {"atmosphere": {"pressure_hpa": 0}, "body": "earth"})
    f, p, cmd, bj = solve(logp, cfg_p2)
    site_check('S3b partial config {"atmosphere":{"pressure_hpa":0},"body":"earth"}', f, p, cmd, nexp=4)

    # S4: stars given by ra/dec only (no pmra/pmdec/plx keys), generated with zero motion
    ls, _ = frames(4, star_fields=("ra", "dec"))
    f, p, cmd, bj = solve(write_log('s4.jsonl', ls), cfg_empty)
    site_check('S4 stars with ra/dec only (pmra/pmdec/plx absent -> 0)', f, p, cmd, nexp=4)

    # S5: large proper motions / parallax, fields given (mu_a cos d convention)
    pmf = lambda i: ((4000.0, -3000.0) if i % 2 == 0 else (-2500.0, 1800.0))
    plxf = lambda i: 800.0 if i % 3 == 0 else 0.0
    ls, _ = frames(4, pm=pmf, plx=plxf, psi_deg=200.0)
    logp5 = write_log('s5.jsonl', ls)
    f, p, cmd, bj = solve(logp5, cfg_empty)
    site_check('S5 large pmra (mu_a cos d) / pmdec / plx (800 mas) given', f, p, cmd, nexp=4)
    # S5b: same geometry, fields dropped -> must NOT match (shows fields are used)
    for ln in ls:
        for s in ln['stars']:
            for k in ('pmra', 'pmdec', 'plx'):
                s.pop(k)
    f, p, cmd, bj = solve(write_log('s5b.jsonl', ls), cfg_empty)
    if f and f[0].get('valid'):
        dn, de = ne_error_m(f[0]['lat_deg'], f[0]['lon_deg'], LAT0, LON0)
        check('S5b dropping pmra/pmdec/plx of S5 changes the fix (fields are used)', math.hypot(dn, de) > 50,
              'dN=%.1f dE=%.1f' % (dn, de))
    elif f and 'integrity' in f[0].get('error', ''):
        # 84" of missing motion per star: the residuals disagree with the noise model and the
        # integrity test (docs/integrity.md) refuses the fix -- the fields are used.
        check('S5b dropping pmra/pmdec/plx of S5 changes the fix (refused by the integrity test)', True)
    else:
        check('S5b dropping pmra/pmdec/plx of S5 changes the fix', False, str(f)[:300])

    # S6: known tilt
    for tilt in [(2.0, -3.0), (-15.0, 10.0)]:
        ls, _ = frames(4, tilt=tilt, psi_deg=75.0)
        f, p, cmd, bj = solve(write_log('s6_%g_%g.jsonl' % tilt, ls), cfg_empty)
        site_check('S6 tilted unit C_AL=R1(%g deg)R2(%g deg), readings by theta_x=atan2(-g_y,-g_z), theta_y=atan2(g_x,-g_z)' % tilt,
                   f, p, cmd, nexp=4)
        hd = [((x.get('heading_deg', float('nan')) - (75 + 40 * k)) + 180) % 360 - 180 for k, x in enumerate(f)]
        check('S6h heading_deg = azimuth of inclinometer x axis (psi) for tilt %s' % (tilt,),
              len(hd) == 4 and all(abs(h) < 1e-3 for h in hd), 'heading errors deg %s' % hd)

    # S7: non-identity, non-symmetric c_sa (row-major, maps F_A into F_S)
    C_SA = R1(25 * D2R) @ R2(-10 * D2R) @ R3(70 * D2R)
    ls, _ = frames(4, c_sa=C_SA, tilt=(1.0, 2.0), psi_deg=10.0)
    logp7 = write_log('s7.jsonl', ls)
    f, p, cmd, bj = solve(logp7, write_cfg('cfg_csa.json', {"c_sa": C_SA.tolist()}))
    site_check('S7 c_sa = R1(25)R2(-10)R3(70) (config with only c_sa, row-major)', f, p, cmd, nexp=4)
    hd = [((x.get('heading_deg', float('nan')) - (10 + 40 * k)) + 180) % 360 - 180 for k, x in enumerate(f)]
    check('S7h heading with non-identity c_sa', len(hd) == 4 and all(abs(h) < 1e-3 for h in hd), 'heading err deg %s' % hd)
    # transposed c_sa must not work (row-major really used)
    f, p, cmd, bj = solve(logp7, write_cfg('cfg_csa_T.json', {"c_sa": C_SA.T.tolist()}))
    bad = (not f) or (not f[0].get('valid')) or math.hypot(*ne_error_m(f[0]['lat_deg'], f[0]['lon_deg'], LAT0, LON0)) > 1000
    check('S7t transposed c_sa gives a different (wrong) fix', bad, '')

    # S8: deflection of the vertical: phi = Phi - xi, lam = Lam - eta/cos(phi)
    ls, _ = frames(4)
    logp8 = write_log('s8.jsonl', ls)
    M, N = radii(LAT0 * D2R)
    xi, eta = 10.0, -6.0
    f, p, cmd, bj = solve(logp8, write_cfg('cfg_defl.json', {"deflection": {"xi_arcsec": xi, "eta_arcsec": eta}}))
    site_check('S8 deflection xi=+10", eta=-6": phi = Phi - xi, lambda = Lambda - eta/cos(phi)', f, p, cmd,
               exp_dn=-M * xi * AS2R, exp_de=-N * eta * AS2R, tol=2.0)

    # S9: latitude bias dphi: reported phi = solved + dphi
    dphi = 2e-5
    f, p, cmd, bj = solve(logp8, write_cfg('cfg_dphi.json', {"calibration": {"dphi_rad": dphi}}))
    site_check('S9 calibration.dphi_rad=2e-5: reported = solved + dphi (north +%.1f m)' % (M * dphi), f, p, cmd,
               exp_dn=M * dphi, exp_de=0.0, tol=2.0)

    # S10: timing dt = true - stamped
    dt = 1.5
    ls, _ = frames(4, stamp_offset_s=dt)
    logp10 = write_log('s10.jsonl', ls)
    f, p, cmd, bj = solve(logp10, write_cfg('cfg_dt.json', {"calibration": {"dt_s": dt}}))
    site_check('S10 stamps = true - 1.5 s, calibration.dt_s=+1.5 (dt = true - stamped) recovers the site', f, p, cmd, nexp=4)
    if f:
        check('S10t fix "t" is the stamped time (info)', f[0].get('t') == ls[0]['t'], 'fix t=%s, stamped=%s' % (f[0].get('t'), ls[0]['t']))
    f, p, cmd, bj = solve(logp10, cfg_empty)
    if f and f[0].get('valid'):
        dn, de = ne_error_m(f[0]['lat_deg'], f[0]['lon_deg'], LAT0, LON0)
        check('S10b same log with dt_s=0 is off by ~Earth rotation in 1.5 s (sanity)', abs(de) > 300, 'dN=%.1f dE=%.1f' % (dn, de))

    # S11: EOP dut1, polar motion
    eop = {"dut1_s": -0.17, "xp_arcsec": 0.25, "yp_arcsec": 0.42}
    ls, _ = frames(4, eop=eop)
    logp11 = write_log('s11.jsonl', ls)
    f, p, cmd, bj = solve(logp11, write_cfg('cfg_eop.json', {"eop": eop}))
    site_check('S11 eop dut1=-0.17 s, xp=0.25", yp=0.42" in log generation and config', f, p, cmd, nexp=4, tol=1.0)
    f, p, cmd, bj = solve(logp11, write_cfg('cfg_eop_dut1only.json', {"eop": {"dut1_s": -0.17}}))
    site_check('S11b eop dut1 only (polar motion left 0: expected error from xp/yp ~ <= 15 m)', f, p, cmd, nexp=4, tol=20.0)

    # S12: atmosphere (refco model, as ERFA atco13)
    atm = {"pressure_hpa": 1000.0, "temp_c": 5.0, "rh": 0.5, "wavelength_um": 0.6}
    ls, _ = frames(4, atm=atm, tilt=(20.0, 0.0))
    logp12 = write_log('s12.jsonl', ls)
    f, p, cmd, bj = solve(logp12, write_cfg('cfg_atm.json', {"atmosphere": atm}))
    site_check('S12 atmosphere 1000 hPa, 5 C, rh 0.5, 0.6 um (log via ERFA atco13), config same', f, p, cmd, nexp=4, tol=5.0)
    f, p, cmd, bj = solve(logp12, cfg_empty)
    if f and f[0].get('valid'):
        dn, de = ne_error_m(f[0]['lat_deg'], f[0]['lon_deg'], LAT0, LON0)
        check('S12b same log with pressure 0 (no refraction) is off (sanity)', math.hypot(dn, de) > 100, 'dN=%.1f dE=%.1f' % (dn, de))

    # S13: inclinometer temperature model + misalignment
    cal = {"r_x": [1e-3, -2e-3, 5e-4], "r_y": [-1.5e-3, 8e-4, 2e-3], "S": [1.01, 0.985],
           "K_S": [1e-3, -2e-3], "K_Z": [2e-5, -3e-5], "T_cal_c": 18.0}
    ls, _ = frames(4, calib=cal, tilt=(6.0, -8.0), incl_temp_c=31.0)
    logp13 = write_log('s13.jsonl', ls)
    f, p, cmd, bj = solve(logp13, write_cfg('cfg_cal.json', {"calibration": cal}))
    site_check('S13 calibration r_x, r_y (C(r)=exp(-[r]x)), S, K_S, K_Z (rad/C), T_cal=18, T=31, tilt (6,-8)', f, p, cmd, nexp=4)
    cal_t = dict(cal); cal_t["r_x"] = [-v for v in cal["r_x"]]; cal_t["r_y"] = [-v for v in cal["r_y"]]
    f2, p2, cmd2, _ = solve(logp13, write_cfg('cfg_cal_rneg.json', {"calibration": cal_t}))
    if f2 and f2[0].get('valid'):
        dn, de = ne_error_m(f2[0]['lat_deg'], f2[0]['lon_deg'], LAT0, LON0)
        check('S13b same with r negated is off (misalignment sign is exercised)', math.hypot(dn, de) > 100, 'dN=%.1f dE=%.1f' % (dn, de))
    # separately: temperature-only and misalignment-only
    cal_T = {"S": [1.02, 0.97], "K_S": [2e-3, -1e-3], "K_Z": [5e-5, -4e-5], "T_cal_c": 20.0}
    ls, _ = frames(4, calib=cal_T, tilt=(5.0, 4.0), incl_temp_c=5.0)
    f, p, cmd, bj = solve(write_log('s13T.jsonl', ls), write_cfg('cfg_calT.json', {"calibration": cal_T}))
    site_check('S13T temperature model only (S, K_S, K_Z), T=5 C, T_cal=20', f, p, cmd, nexp=4)
    cal_r = {"r_x": [0, 3e-3, -2e-3], "r_y": [2e-3, 0, 1e-3]}
    ls, _ = frames(4, calib=cal_r, tilt=(10.0, 3.0))
    f, p, cmd, bj = solve(write_log('s13r.jsonl', ls), write_cfg('cfg_calr.json', {"calibration": cal_r}))
    site_check('S13r misalignment only r_x=[0,3e-3,-2e-3], r_y=[2e-3,0,1e-3]', f, p, cmd, nexp=4)

    # S14: other sites / hemisphere / dates
    for (la, lo, t) in [(-33.8688, 151.2093, "2021-03-15T12:00:00Z"), (64.1466, -21.9426, "2021-12-20T23:30:00.5Z"),
                        (0.5, 179.9, "2021-09-10T06:00:00.000Z")]:
        st = Site(la, lo)
        l1, _ = frame(t, st, psi_deg=123.0, tilt=(3, 1), seed=7)
        l2, _ = frame(add_seconds(t, 1.0) if '.' in t else add_seconds(t, 1.0), st, psi_deg=300.0, tilt=(-2, 4), seed=8)
        f, p, cmd, bj = solve(write_log('s14_%g_%g.jsonl' % (la, lo), [l1, l2]), cfg_empty)
        site_check('S14 site lat %g lon %g at %s (t format as written)' % (la, lo, t), f, p, cmd, lat0=la, lon0=lo, nexp=2)

    # S15: heading_deg iff q_si; orientation optional
    ls, _ = frames(4)
    del ls[1]['q_si']; del ls[3]['q_si']
    ls[2]['orientation'] = 7
    f, p, cmd, bj = solve(write_log('s15.jsonl', ls), cfg_empty)
    has = [('heading_deg' in x) for x in f]
    check('S15 heading_deg present iff q_si given (frames 1,3 with q_si; 2,4 without)', has == [True, False, True, False],
          'heading present per fix: %s' % has)
    site_check('S15b frames without q_si still solved', f, p, cmd, nexp=4)

    # S16: output fields and types
    ls, _ = frames(2)
    f, p, cmd, bj = solve(write_log('s16.jsonl', ls), cfg_empty)
    req = {"t": str, "lat_deg": float, "lon_deg": float, "sigma_geo_m": float, "cov_north_east_m2": list,
           "n_stars": int, "n_frames": int, "rms_residual_arcsec": float, "valid": bool}
    problems = []
    for x in f:
        for k, ty in req.items():
            if k not in x:
                problems.append('missing ' + k)
            elif ty is float and not isinstance(x[k], (int, float)) or isinstance(x[k], bool) and ty is not bool:
                problems.append('%s type %s' % (k, type(x[k]).__name__))
            elif ty in (str, int, bool, list) and not isinstance(x[k], ty):
                problems.append('%s type %s' % (k, type(x[k]).__name__))
        c = x.get('cov_north_east_m2')
        if not (isinstance(c, list) and len(c) == 2 and all(isinstance(r, list) and len(r) == 2 for r in c)):
            problems.append('cov not 2x2: %r' % (c,))
        else:
            if abs(c[0][1] - c[1][0]) > 1e-6 * max(1, abs(c[0][0])):
                problems.append('cov not symmetric')
            tr = c[0][0] + c[1][1]
            if abs(math.sqrt(tr) - x['sigma_geo_m']) > 1e-6 * x['sigma_geo_m']:
                problems.append('sigma_geo != sqrt(trace cov): %g vs %g' % (x['sigma_geo_m'], math.sqrt(tr)))
        if x.get('n_stars') != 10 or x.get('n_frames') != 1:
            problems.append('n_stars/n_frames %s/%s' % (x.get('n_stars'), x.get('n_frames')))
        if x.get('t') != ls[f.index(x)]['t']:
            problems.append('t %s != %s' % (x.get('t'), ls[f.index(x)]['t']))
        if not x.get('rms_residual_arcsec', 1) < 0.01:
            problems.append('rms_residual %s on noise-free data' % x.get('rms_residual_arcsec'))
    check('S16 fix fields/types per §4 (t str, lat/lon/sigma/rms numbers, cov 2x2 symmetric, n_* int, valid bool; sigma_geo=sqrt(l1+l2))',
          f and not problems and not bj, '; '.join(problems) + (' non-JSON stdout: %s' % bj if bj else ''))

    # S17: pooled fix: --batch, mean time of its frames, n_frames
    ls, _ = frames(4)
    logp17 = write_log('s17.jsonl', ls)
    f, p, cmd, bj = solve(logp17, cfg_empty, ['--batch', '4'])
    ok = len(f) == 1 and f[0].get('n_frames') == 4 and f[0].get('n_stars') == 40 and f[0].get('t') == "2021-06-01T04:12:01.000Z"
    check('S17 --batch 4: one pooled fix, n_frames 4, n_stars 40, t = mean time 04:12:01.000Z', ok,
          'got %s' % ([{k: x.get(k) for k in ('t', 'n_frames', 'n_stars', 'valid')} for x in f]))
    site_check('S17b pooled fix position', f, p, cmd, nexp=1)
    ls, _ = frames(4, orientation=None)
    ls[0]['orientation'] = 1; ls[1]['orientation'] = 1; ls[2]['orientation'] = 2; ls[3]['orientation'] = 2
    f, p, cmd, bj = solve(write_log('s17c.jsonl', ls), cfg_empty, ['--per-orientation'])
    ok = len(f) == 2 and all(x.get('n_frames') == 2 for x in f)
    ts = sorted(x.get('t') for x in f)
    check('S17c --per-orientation: two fixes of 2 frames, mean times', ok and ts == ["2021-06-01T04:12:00.500Z", "2021-06-01T04:12:01.500Z"],
          'got %s' % ([{k: x.get(k) for k in ('t', 'n_frames', 'n_stars', 'valid')} for x in f]))

    # S18: rms_residual_arcsec = RMS of delta eps_i = -e_i/cos(eps_i) with one star perturbed in elevation
    ln, tr = frame(T0, SITE, psi_deg=45.0, seed=11, nstars=10)
    # perturb star 0 by 30 arcsec toward the zenith (up = -g)
    gS = tr['gA']  # c_sa identity
    s = np.array(ln['stars'][0]['v'])
    up = -gS
    perp = up - s * (s @ up); perp /= np.linalg.norm(perp)
    d = 30 * AS2R
    s2 = s * math.cos(d) + perp * math.sin(d)
    ln['stars'][0]['v'] = list(map(float, s2))
    f, p, cmd, bj = solve(write_log('s18.jsonl', [ln]), cfg_empty, ['--no-diurnal-iteration'])
    # reference: own eq.25 solve with the truth-frame star vectors
    C_ST = tr['C_SI'] @ tr['C_FI'].T  # C_SI C_IF = C_SF
    meas = np.array([st['v'] for st in ln['stars']])
    gam = meas @ gS
    SF = np.array([C_ST.T @ t['sS'] for t in tr['stars']])
    g = np.linalg.solve(SF.T @ SF, SF.T @ gam)
    g = g / np.linalg.norm(g)   # g_F in eq. 14 taken as the unit gravity of the reported fix
    e = gam - SF @ g
    eps = np.array([t['el_rad'] for t in tr['stars']])
    rms_ref = math.sqrt(np.mean((-e / np.cos(eps)) ** 2)) / AS2R
    got = f[0].get('rms_residual_arcsec') if f else None
    check('S18 rms_residual_arcsec = RMS(-e_i/cos eps_i), e_i with the unit g_F of the fix (one star +30" in elevation)',
          got is not None and abs(got - rms_ref) < 0.01 * rms_ref, 'got %s, own reference %.3f (with the un-normalised eq.25 g* it would be ~19%% larger)' % (got, rms_ref))

    # S19: covariance magnitude vs own eq. 26-52 implementation (informational)
    ln, tr = frame(T0, SITE, psi_deg=45.0, seed=12, nstars=10, tilt=(2, 1))
    f, p, cmd, bj = solve(write_log('s19.jsonl', [ln]), cfg_empty)
    ss = 7.2 * AS2R; sg = 3.6 * AS2R
    SF = np.array([(tr['C_SI'] @ tr['C_FI'].T).T @ t['sS'] for t in tr['stars']])
    SS = np.array([t['sS'] for t in tr['stars']])
    gSv = tr['gA']
    H = SF.T @ SF
    Sp = np.linalg.solve(H, SF.T)
    Ps = np.diag(ss**2 * (1 - (SS @ gSv) ** 2))
    Rg = sg**2 * (np.eye(3) - np.outer(gSv, gSv))
    P = Sp @ (Ps + SS @ Rg @ SS.T) @ Sp.T
    la, lo = LAT0 * D2R, LON0 * D2R
    Ctf = C_TF(la, lo)
    M, N = radii(la)
    J = np.diag([M, N]) @ (-Ctf[:2])   # dphi = -north.dg, cos(phi) dlam = -east.dg
    Pne = J @ P @ J.T
    sig_ref = math.sqrt(np.trace(Pne))
    got = f[0].get('sigma_geo_m') if f else None
    check('S19 sigma_geo_m vs own P = S+(P_s + S_S C_SA R_g C_SA^T S_S^T)S+^T, R_s=sigma_s^2(I-ss^T), R_g=sigma_g^2(I-gg^T) (info)',
          got is not None and abs(got - sig_ref) < 0.02 * sig_ref,
          'got %s, own %.2f; cov got %s own %s' % (got, sig_ref, f[0].get('cov_north_east_m2') if f else None, Pne.round(1).tolist()))

    # ---------------- invalid frames and malformed lines
    ls, _ = frames(3)
    two = json.loads(json.dumps(ls[1])); two['stars'] = two['stars'][:2]
    lines = [ls[0], two, ls[2]]
    f, p, cmd, bj = solve(write_log('e1.jsonl', lines), cfg_empty)
    ok = len(f) == 3 and f[1].get('valid') is False and isinstance(f[1].get('error'), str) and f[1].get('t') == two['t'] \
        and f[0].get('valid') and f[2].get('valid')
    check('E1 frame with only 2 stars: one line with t, "valid": false, "error" string; next frame solved', ok,
          'stdout=%s rc=%d' % (p.stdout.strip()[:600], p.returncode))

    # coplanar/degenerate: 3 identical stars
    deg = json.loads(json.dumps(ls[1])); deg['stars'] = [ls[1]['stars'][0]] * 4
    f, p, cmd, bj = solve(write_log('e1b.jsonl', [deg, ls[2]]), cfg_empty)
    ok = len(f) == 2 and f[0].get('valid') is False and isinstance(f[0].get('error'), str) and f[1].get('valid')
    check('E1b degenerate frame (4 copies of one star): valid false + error, tool continues', ok, 'stdout=%s' % p.stdout.strip()[:500])

    # E1c: rank-1 geometry (one star repeated N times) must not be a valid fix
    lnd, _ = frame(T0, SITE, psi_deg=45.0, seed=11, nstars=10)
    bad_valid = []
    for n in range(3, 11):
        for which in (0, 1):
            l = json.loads(json.dumps(lnd)); l['stars'] = [lnd['stars'][which]] * n
            f, p, cmd, bj = solve(write_log('e1c.jsonl', [l]), cfg_empty)
            if f and f[0].get('valid'):
                bad_valid.append('%dx star%d -> valid lat=%.3f sigma_geo=%.3g rms=%.0f"' % (n, which, f[0]['lat_deg'], f[0]['sigma_geo_m'], f[0]['rms_residual_arcsec']))
    check('E1c rank-1 geometry (one star repeated 3..10 times, seed 11 frame, stars 0 and 1): every case valid:false',
          not bad_valid, '%d/16 accepted as valid: %s' % (len(bad_valid), '; '.join(bad_valid[:4])))
    # E1d: three distinct stars within 20 arcsec of each other: either rejected or an honest (huge) sigma
    l = json.loads(json.dumps(lnd))
    base = np.array(l['stars'][0]['v'])
    ortho1 = np.cross(base, [1, 0, 0]); ortho1 /= np.linalg.norm(ortho1); ortho2 = np.cross(base, ortho1)
    st = []
    ra0, dec0 = l['stars'][0]['ra'] * D2R, l['stars'][0]['dec'] * D2R
    for k, (a, b) in enumerate([(0, 0), (20, 0), (0, 20)]):
        lnk, _ = frame(T0, SITE, psi_deg=45.0, seed=11, nstars=1, stars_override=[(ra0 + a * AS2R / math.cos(dec0), dec0 + b * AS2R)])
        st.append(lnk['stars'][0])
    l['stars'] = st
    f, p, cmd, bj = solve(write_log('e1d.jsonl', [l]), cfg_empty)
    x = f[0] if f else {}
    ok = x.get('valid') is False or (x.get('sigma_geo_m', 0) > 1e5)
    check('E1d three stars within 20" of each other: rejected or sigma_geo_m honest (>100 km)', ok, 'fix=%s' % json.dumps(x)[:300])

    # E1e: physically invalid inputs on otherwise good frames
    variants = {}
    l = json.loads(json.dumps(ls[1])); l['stars'][0]['v'] = [0.0, 0.0, 2.0]; variants['v not unit [0,0,2]'] = l
    l = json.loads(json.dumps(ls[1])); l['incl']['x_deg'] = 95.0; variants['incl x_deg 95 (outside +-50 deg range, > 90)'] = l
    l = json.loads(json.dumps(ls[1])); l['stars'][0]['dec'] = 123.0; variants['dec 123 deg'] = l
    l = json.loads(json.dumps(ls[1])); l['stars'][0].pop('dec'); variants['ra without dec'] = l
    l = json.loads(json.dumps(ls[1])); l['q_si'] = [2, 0, 0, 0]; variants['q_si not unit [2,0,0,0]'] = l
    l = json.loads(json.dumps(ls[1])); l['stars'][0]['v'] = [0, 0, 0]; variants['v zero vector'] = l
    for name, l in variants.items():
        f, p, cmd, bj = solve(write_log('e1e.jsonl', [l, ls[2]]), cfg_empty)
        first = f[0] if f else {}
        if first.get('valid'):
            dn, de = ne_error_m(first['lat_deg'], first['lon_deg'], LAT0, LON0)
            desc = 'valid:true dN=%.1f dE=%.1f n_stars=%s heading=%s' % (dn, de, first.get('n_stars'), first.get('heading_deg'))
        else:
            desc = 'valid:false error=%s' % first.get('error')
        cont = len(f) == 2 and f[1].get('valid')
        check('E1e %s: reported (invalid / star dropped with message) and tool continues' % name,
              cont and (not first.get('valid') or 'drop' in p.stderr.lower() or 'ignor' in p.stderr.lower() or first.get('n_stars') == 9 or ('q_si' in name and 'heading_deg' not in first)),
              desc + ' | stderr: ' + p.stderr.strip().splitlines()[0][:200] if p.stderr.strip() else desc)

    malformed = [
        'this is not json',
        '{"t": "2021-06-01T04:12:00.250Z", "stars": [',
        '{"stars": ' + json.dumps(ls[0]['stars']) + ', "incl": {"x_deg": 0, "y_deg": 0, "temp_c": 20}}',  # no t
        '{"t": "not-a-time", "stars": ' + json.dumps(ls[0]['stars']) + ', "incl": {"x_deg": 0, "y_deg": 0, "temp_c": 20}}',
        '{"t": "2021-06-01T04:12:00.250Z", "stars": ' + json.dumps(ls[0]['stars']) + '}',  # no incl
        '{"t": "2021-06-01T04:12:00.250Z", "stars": [{"id": 1, "v": [0, 1], "ra": 10, "dec": 10}], "incl": {"x_deg": 0, "y_deg": 0, "temp_c": 20}}',
        '[1,2,3]',
    ]
    lines = [ls[0]] + malformed + [ls[2]]
    logpm = write_log('e2.jsonl', lines)
    f, p, cmd, bj = solve(logpm, cfg_empty)
    valid = [x for x in f if x.get('valid')]
    invalid = [x for x in f if not x.get('valid')]
    errs_ok = all(isinstance(x.get('error'), str) and x.get('error') for x in invalid)
    ok = p.returncode in (0, 1, 2) and len(valid) == 2 and errs_ok and ('malformed' in p.stderr or 'error' in p.stderr.lower())
    check('E2 malformed lines (%d kinds) between two good frames: tool continues, both good frames solved, errors reported/counted' % len(malformed),
          ok, 'rc=%d valid=%d invalid=%d; stdout invalid lines=%s; stderr=%s' % (p.returncode, len(valid), len(invalid),
                                                                              json.dumps(invalid)[:800], p.stderr.strip()[:1200]))
    # blank line and trailing whitespace / CRLF
    txt = json.dumps(ls[0]) + '\r\n\n   \n' + json.dumps(ls[2]) + '\n'
    pth = os.path.join(WD, 'e3.jsonl'); open(pth, 'w', newline='').write(txt)
    f, p, cmd, bj = solve(pth, cfg_empty)
    check('E3 CRLF line ending and blank lines between frames', len([x for x in f if x.get('valid')]) == 2,
          'stdout=%s stderr=%s' % (p.stdout.strip()[:400], p.stderr.strip()[:400]))
    # unknown id without ra/dec and without q_si
    unk = json.loads(json.dumps(ls[1]))
    for s in unk['stars']:
        s.pop('ra'); s.pop('dec'); s.pop('pmra'); s.pop('pmdec'); s.pop('plx'); s['id'] = 7
    unk.pop('q_si')
    f, p, cmd, bj = solve(write_log('e4.jsonl', [unk, ls[2]]), cfg_empty)
    ok = len(f) == 2 and f[0].get('valid') is False and isinstance(f[0].get('error'), str) and f[1].get('valid')
    check('E4 stars with unknown id, no ra/dec, no q_si: one invalid fix line with error, tool continues', ok,
          'stdout=%s stderr=%s' % (p.stdout.strip()[:500], p.stderr.strip()[:500]))
    # missing log file
    f, p, cmd, bj = solve(os.path.join(WD, 'does-not-exist.jsonl'), cfg_empty)
    check('E5 missing log file: non-zero exit and message', p.returncode != 0 and p.stderr.strip(), 'rc=%d stderr=%s' % (p.returncode, p.stderr.strip()[:300]))
    # malformed config
    f, p, cmd, bj = solve(logp, write_cfg('cfg_bad.json', '{"c_sa": [[1,0,0],[0,1,0]]}'))
    check('E6 malformed config (c_sa 2x3): non-zero exit and clear message, no fixes', p.returncode != 0 and not f and p.stderr.strip(),
          'rc=%d nfix=%d stderr=%s' % (p.returncode, len(f), p.stderr.strip()[:300]))
    f, p, cmd, bj = solve(logp, write_cfg('cfg_bad2.json', '{"noise": {"sigma_star_arcsec": "big"}}'))
    check('E6b config with wrong type (string sigma): rejected with message', p.returncode != 0 and p.stderr.strip(),
          'rc=%d nfix=%d stderr=%s' % (p.returncode, len(f), p.stderr.strip()[:300]))
    # stdin
    p = subprocess.run([DSS, 'solve', '--log', '-'], input=open(logp).read(), capture_output=True, text=True)
    check("E7 --log - reads stdin", len(p.stdout.splitlines()) == 4, 'rc=%d' % p.returncode)

    print()
    npass = sum(1 for r in RESULTS if r[1])
    print('%d/%d PASS' % (npass, len(RESULTS)))
    sys.exit(0 if npass == len(RESULTS) else 1)


if __name__ == '__main__':
    main()
