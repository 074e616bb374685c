# usage: nice -n 10 /usr/bin/python3 data/wall_check/wall_law.py [--no-bins]   (needs h5py, numpy, scipy)
# The sidewall law from the shipped DEM profiles. For every steady profile (data/profiles/*.h5 and
# validation/*.h5; the two checkpoints' sets with wall contacts as extra targets of their scene;
# transient/*.h5 shown, never fitted): the wall-column bins with I, q6, phi, u_rms, slip, stress
# ratios and the lateral stress ratio K = sigma_w/P_h; candidate laws for K with leave-one-scene-out
# checks; the slip-based alternative (wall friction against slip/sqrt(T), T = u_rms^2); K in the bulk.
# Prints markdown tables; --no-bins leaves out the per-bin tables at the end.
import glob, json, math, os, sys
import h5py
import numpy as np
from scipy.optimize import least_squares

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, '..'))
RHO = 6.0 / math.pi
MATERIAL, SLIDING, EDGE = 0.3, 0.05, 1.0   # the sliding wall bins of fitting/wall_friction.hpp
MIN_MUPW_TAU = 0.01                         # below it the wall traction is not measurable from sigma_xz
BULK_Z = 2.5                                # bulk columns: |z| <= 2.5, at least 2 d from a wall
PRINT_BINS = '--no-bins' not in sys.argv

rheo = json.load(open(os.path.join(DATA, 'rheology', 'fitted_continuum.json')))
Q6_DIS, Q6_ORD = rheo['disordered']['q6'], rheo['ordered']['q6']
def wq6(q6): return (q6 - Q6_DIS) / (Q6_ORD - Q6_DIS)   # the rheology's q6 weight (linear_q6, not clamped)


def free_surface(y, phi):
    """fitting/profile_data.cpp: where phi falls to half its largest value (linear between centres)."""
    v = np.nan_to_num(phi); half = 0.5 * v.max(); dy = y[1] - y[0]
    if v[-1] >= half: return y[-1] + 0.5 * dy
    for i in range(len(y) - 2, -1, -1):
        if v[i] >= half: return y[i] + (v[i] - half) / (v[i] - v[i + 1]) * (y[i + 1] - y[i])
    return 0.0


def hydrostatic(phi, dy, beta):
    """P_h = rho_p g cos(beta) (phi_i/2 + sum_{j>i} phi_j) dy, per column (fitting/friction_measure.cpp)."""
    p = np.nan_to_num(phi)
    above = np.flipud(np.cumsum(np.flipud(p), axis=0)) - p
    return RHO * math.cos(beta) * (0.5 * p + above) * dy


class Scene:
    """One averaged state: a profiles file (/mean), or one set of a checkpoint."""
    def __init__(self, label, group, mean, y, z, mupw, beta_deg, nsets, wall=None, std=None, fitted=True):
        self.label, self.group, self.m, self.y, self.z = label, group, mean, y, z
        self.mupw, self.beta, self.nsets, self.wall, self.std, self.fitted = mupw, math.radians(beta_deg), nsets, wall, std, fitted
        self.dy, self.dz = y[1] - y[0], z[1] - z[0]
        self.Ph = hydrostatic(mean['phi'], self.dy, self.beta)
        vx = mean['vx']
        dvz = np.empty_like(vx)                         # d vx/dz: central inside, one-sided in the wall columns
        dvz[:, 1:-1] = (vx[:, 2:] - vx[:, :-2]) / (2 * self.dz)
        dvz[:, 0] = (vx[:, 1] - vx[:, 0]) / self.dz; dvz[:, -1] = (vx[:, -1] - vx[:, -2]) / self.dz
        with np.errstate(invalid='ignore', divide='ignore'):
            self.Ic = np.hypot(mean['shear_rate'], dvz) / np.sqrt(self.Ph / RHO)   # the continuum measure's I
        self.vmax = np.nanmax(vx)
        self.H = [free_surface(y, mean['phi'][:, k]) for k in range(vx.shape[1])]
        self.bulk = [k for k in range(len(z)) if abs(z[k]) <= BULK_Z + 1e-9]

    def selected(self, i, k):
        m = self.m
        return (m['phi'][i, k] >= MATERIAL and m['vx'][i, k] >= SLIDING * self.vmax
                and self.y[i] >= EDGE and self.H[k] - self.y[i] >= EDGE)

    def wall_bins(self):
        m, nz, rows = self.m, self.m['vx'].shape[1], []
        for side, k, kn in ((0, 0, 1), (1, nz - 1, nz - 2)):
            for i in range(len(self.y)):
                if not self.selected(i, k): continue
                P = self.Ph[i, k]; szz, syy = -m['stress_zz'][i, k], -m['stress_yy'][i, k]
                if self.wall is not None:
                    sw, tw, src = abs(self.wall['normal_stress'][i, side]), abs(self.wall['shear_stress'][i, side]), 'contacts'
                else:
                    sw, src = szz, 'sigma_zz'
                    tw = abs(1.5 * m['stress_xz'][i, k] - 0.5 * m['stress_xz'][i, kn])   # sigma_xz extrapolated to the wall
                slip, T = m['vx'][i, k], m['u_rms'][i, k] ** 2
                b = self.bulk
                Phb = float(np.mean(self.Ph[i, b]))
                rows.append(dict(scene=self, side='LR'[side], y=self.y[i], Ic=self.Ic[i, k], I=m['inertial_number'][i, k],
                                 q6=m['q6'][i, k], q6l=m['q6_local'][i, k], phi=m['phi'][i, k], u=m['u_rms'][i, k],
                                 slip=slip, szz=szz / P, syy=syy / P, zy=szz / syy, K=sw / P, tw=tw / P,
                                 sxy=m['stress_xy'][i, k] / P, frac=tw / (self.mupw * sw), s=slip / math.sqrt(T),
                                 Ph=P, src=src, depth=(self.H[k] - self.y[i]) / self.H[k],
                                 # the same height in the bulk columns
                                 Phb=Phb, Kb=sw / Phb, pw=P / Phb, zzw=szz / float(np.mean(-m['stress_zz'][i, b])),
                                 Ib=float(np.nanmean(self.Ic[i, b])), q6b=float(np.nanmean(m['q6'][i, b])), row=i))
        return rows

    def bulk_bins(self):
        m, rows = self.m, []
        for k in self.bulk:
            for i in range(len(self.y)):
                if not self.selected(i, k): continue
                rows.append(dict(scene=self, Ic=self.Ic[i, k], I=m['inertial_number'][i, k], q6=m['q6'][i, k],
                                 zy=m['stress_zz'][i, k] / m['stress_yy'][i, k], xy=m['stress_xx'][i, k] / m['stress_yy'][i, k],
                                 syy=-m['stress_yy'][i, k] / self.Ph[i, k], Kb=-m['stress_zz'][i, k] / self.Ph[i, k], Ph=self.Ph[i, k]))
        return rows


def load_profiles():
    scenes = []
    for fn in sorted(glob.glob(os.path.join(DATA, 'profiles', '*.h5')) + glob.glob(os.path.join(DATA, 'profiles', 'validation', '*.h5'))
                     + glob.glob(os.path.join(DATA, 'profiles', 'transient', '*.h5'))):
        f = h5py.File(fn, 'r'); s = f['scene'].attrs
        mean = {k: f['mean'][k][:] for k in f['mean']}; std = {k: f['std'][k][:] for k in f['std']}
        wall = {k: f['wall/mean'][k][:] for k in f['wall/mean']} if 'wall' in f else None
        transient = os.sep + 'transient' + os.sep in fn
        lab = ('transient/' if transient else '') + os.path.basename(fn).replace('.h5', '').replace('paper_', '')
        nsets = len(f['sets/flow_rate'][:]) if 'sets/flow_rate' in f else int(s['run.sets'])
        scenes.append(Scene(lab, lab, mean, f['grid/y'][:], f['grid/z'][:], float(s['channel.wall_friction']),
                            float(s['channel.inclination_deg']), nsets, wall, std, fitted=not transient))
    return scenes


def load_checkpoints(scenes):
    """Each checkpoint set as a Scene; those with wall contacts are extra targets of their profile's scene."""
    extra, per_set = [], []
    for fn in sorted(glob.glob(os.path.join(HERE, '*.checkpoint.h5'))):
        f = h5py.File(fn, 'r'); s = f['scene'].attrs; g = f['measurement']
        mupw, beta = float(s['channel.wall_friction']), float(s['channel.inclination_deg'])
        group = next(sc.group for sc in scenes if sc.fitted and sc.label == 'b28_n4500_l10_mupw%g' % mupw)
        ny, nz = g['set0/phi'].shape
        y = (np.arange(ny) + 0.5) * float(s['measure.bin_dy'])
        z = -0.5 * float(s['channel.width']) + (np.arange(nz) + 0.5) * float(s['measure.bin_dz'])
        for k in sorted(k for k in g if k.startswith('set')):
            mean = {n: g[k][n][:] for n in g[k] if isinstance(g[k][n], h5py.Dataset)}
            wall = {n: g[k]['wall'][n][:] for n in g[k]['wall']} if 'wall' in g[k] else None
            n = int(k[3:]) + 1
            sc = Scene('%s set %d' % (group, n), group, mean, y, z, mupw, beta, 1, None)
            rows = sc.wall_bins()
            per_set.append((group, n, wsum(rows, 'K'), wsum(rows, 'Kb'), wsum(rows, 'Ib'), wsum(rows, 'q6b'), len(rows), wall is not None, rows))
            if wall is not None:
                extra.append(Scene('%s set %d (contacts)' % (group, n), group, mean, y, z, mupw, beta, 1, wall, fitted=False))
    return extra, per_set


def wsum(rows, key, w='Ph'):
    """Force-weighted mean sum(x P_h)/sum(P_h) over the bins (for K: sum sigma_w / sum P_h)."""
    a = np.array([r[key] for r in rows], float); b = np.array([r[w] for r in rows], float); ok = np.isfinite(a)
    return float(np.sum(a[ok] * b[ok]) / np.sum(b[ok])) if ok.any() else np.nan


# ---------------------------------------------------------------- laws
FORMS = {
    # name: (parameter names, model(p, I, q6, x), initial p, equation)
    'const': (['K0'], lambda p, I, q, x: p[0] + 0 * I, [0.85], 'K0'),
    'I_lin': (['K0', 'K1'], lambda p, I, q, x: p[0] + p[1] * I, [0.85, 0.0], 'K0 + K1 I'),
    'I_sat': (['Kinf', 'dK', 'I0'], lambda p, I, q, x: p[0] + p[1] / (1 + abs(p[2]) / np.maximum(I, 1e-9)), [0.8, 0.1, 0.3],
              'Kinf + dK/(1 + I0/I)'),
    'q6_lin': (['K0', 'Kq'], lambda p, I, q, x: p[0] + p[1] * q, [0.85, 0.0], 'K0 + Kq q6'),
    'I_q6': (['Kd0', 'Kd1', 'Ko0', 'Ko1'], lambda p, I, q, x: (p[0] + p[1] * I) + wq6(q) * ((p[2] + p[3] * I) - (p[0] + p[1] * I)),
             [0.85, 0.0, 0.85, 0.0], 'Kd(I) + w(q6) [Ko(I) - Kd(I)], K_state(I) = K_state0 + K_state1 I'),
    'slip': (['K0', 'Ks'], lambda p, I, q, x: p[0] + p[1] * x, [0.85, 0.0], 'K0 + Ks slip/sqrt(T)'),
}
# law id: (form, inputs, target, description). inputs 'wall': the wall column's own I_c, q6 (slip/sqrt(T));
# 'row': the mean I_c, q6 of the bulk columns at the same height; 'local': a bulk law fitted on the bulk
# bins' -sigma_zz/P_h and averaged over the bulk columns of the wall bin's height. Target K = sigma_w/P_h
# of the wall column, or K* = sigma_w/P_h of the bulk columns (the same height).
LAWS = [
    ('W0', 'const', 'wall', 'K', 'K = K0, one number'),
    ('W1', 'I_lin', 'wall', 'K', 'K(I) linear, wall-column I'),
    ('W2', 'I_sat', 'wall', 'K', 'K(I) saturating, wall-column I'),
    ('W3', 'q6_lin', 'wall', 'K', 'K(q6) linear, wall-column q6'),
    ('W4', 'I_q6', 'wall', 'K', 'K(I, q6) linear_q6, wall column'),
    ('W5', 'slip', 'wall', 'K', 'K(slip/sqrt(T)) linear'),
    ('B0', 'const', 'row', 'Kb', 'K* = K0, one number'),
    ('B1', 'I_lin', 'row', 'Kb', 'K*(I) linear, bulk I at that height'),
    ('B3', 'q6_lin', 'row', 'Kb', 'K*(q6) linear, bulk q6 at that height'),
    ('B4', 'I_q6', 'row', 'Kb', 'K*(I, q6) linear_q6, bulk I and q6 at that height'),
    ('L4', 'I_q6', 'local', 'Kb', 'K* = <-szz/P_h (I, q6)> over the bulk columns, a bulk law fitted on bulk bins'),
]


def inputs(rows, how):
    if how == 'wall': return (np.array([r['Ic'] for r in rows]), np.array([r['q6'] for r in rows]), np.array([r['s'] for r in rows]))
    return (np.array([r['Ib'] for r in rows]), np.array([r['q6b'] for r in rows]), np.zeros(len(rows)))


def fit_form(form, I, q, x, yv, wt):
    names, model, p0, _ = FORMS[form]
    ok = np.isfinite(yv) & np.isfinite(I) & np.isfinite(q); wt = wt / wt[ok].mean()
    res = least_squares(lambda p: np.sqrt(wt[ok]) * (model(p, I[ok], q[ok], x[ok]) - yv[ok]), p0)
    dof = max(ok.sum() - len(p0), 1); s2 = np.sum(res.fun ** 2) / dof
    try: se = np.sqrt(np.diag(np.linalg.inv(res.jac.T @ res.jac) * s2))
    except np.linalg.LinAlgError: se = np.full(len(p0), np.nan)
    p = res.x.copy()
    if form == 'I_sat': p[2] = abs(p[2])
    return p, se, res.x


class Law:
    def __init__(self, lid, form, how, target, text):
        self.id, self.form, self.how, self.target, self.text = lid, form, how, target, text

    def fit(self, wall_rows, bulk_rows):
        if self.how == 'local':
            b = bulk_rows
            I, q = np.array([r['Ic'] for r in b]), np.array([r['q6'] for r in b])
            yv, wt = np.array([r['Kb'] for r in b]), np.array([r['Ph'] for r in b])
            return fit_form(self.form, I, q, np.zeros(len(b)), yv, wt)
        I, q, x = inputs(wall_rows, self.how)
        return fit_form(self.form, I, q, x, np.array([r[self.target] for r in wall_rows]), np.array([r['Ph'] for r in wall_rows]))

    def predict(self, raw, rows):
        model = FORMS[self.form][1]
        if self.how == 'local':
            out = []
            for r in rows:
                s, i = r['scene'], r['row']
                ks = [k for k in s.bulk if s.selected(i, k)] or s.bulk
                out.append(np.nanmean([model(raw, s.Ic[i, k], s.m['q6'][i, k], 0.0) for k in ks]))
            return np.array(out)
        I, q, x = inputs(rows, self.how)
        return model(raw, I, q, x)


def rms_resid(law, raw, rows):
    yv = np.array([r[law.target] for r in rows]); w = np.array([r['Ph'] for r in rows]); pr = law.predict(raw, rows)
    ok = np.isfinite(yv) & np.isfinite(pr)
    return math.sqrt(np.sum(w[ok] * (pr[ok] - yv[ok]) ** 2) / np.sum(w[ok]))


def wmean(vals, rows):
    w = np.array([r['Ph'] for r in rows]); v = np.asarray(vals, float); ok = np.isfinite(v)
    return float(np.sum(v[ok] * w[ok]) / np.sum(w[ok]))


# ---------------------------------------------------------------- output
def fmt(f, v):
    if isinstance(v, str): return v
    if v is None or (isinstance(v, float) and not math.isfinite(v)): return '–'
    return f % v


def table(head, rows, fmts):
    print('| ' + ' | '.join(head) + ' |'); print('|' + '---|' * len(head))
    for r in rows: print('| ' + ' | '.join(fmt(f, v) for f, v in zip(fmts, r)) + ' |')
    print()


def sliding_fraction(rows):
    return sum(r['tw'] * r['Ph'] for r in rows) / sum(r['scene'].mupw * r['K'] * r['Ph'] for r in rows)


def main():
    np.seterr(invalid='ignore', divide='ignore')
    scenes = load_profiles()
    extra, per_set = load_checkpoints(scenes)
    steady = [s for s in scenes if s.fitted]
    transient = [s for s in scenes if not s.fitted]
    bins = {s.label: s.wall_bins() for s in scenes + extra}
    bulk = {s.label: s.bulk_bins() for s in scenes + extra}
    fitrows = [r for s in steady for r in bins[s.label]]
    fitbulk = [r for s in steady for r in bulk[s.label]]
    groups = [s.group for s in steady]
    contact_rows = [r for s in steady + extra if s.mupw >= MIN_MUPW_TAU and s.wall is not None for r in bins[s.label]]

    print('# Sidewall law from the shipped DEM profiles\n')
    print('Wall-column bins: the columns z = ±%.1f beside each sidewall with φ ≥ 0.3, vx ≥ 5 %% of the largest vx, centre ≥ 1 d '
          'from the base and from that column\'s free surface (φ at half its largest). P_h per column from φ. '
          'σw: the wall contacts\' normal stress where the file has them (`/wall`), else −σzz of the wall column. '
          'K = σw/P_h with P_h of the wall column; K* = σw/P_h with P_h the mean of the bulk columns |z| ≤ %.1f at the same '
          'height. τw: the contacts, else σxz of the wall column extrapolated to the wall, (3 σxz(0.5) − σxz(1.5))/2 (biased by '
          '≈ 0.01–0.02 P_h; not used at μpw < 0.01). I = I_c = |∇vx| d/√(P_h/ρp) (the continuum measure; I_inv is the '
          'profiles\' own `inertial_number`). slip = vx of the wall column (centre 0.5 d from the wall), T = u_rms² '
          '(u_rms = √(⟨|v′|²⟩/3), one component). Means over bins are force-weighted, Σ x P_h/Σ P_h. q6 weight '
          'w = (q6 − %.3f)/(%.3f − %.3f) as the rheology (data/rheology/fitted_continuum.json).\n' % (steady[0].z[-1], BULK_Z, Q6_DIS, Q6_ORD, Q6_DIS))

    # ---- per-scene summary
    print('## 1. Wall columns per scene (force-weighted means over the wall bins)\n')
    head = ['scene', 'μpw', 'σw from', 'bins', 'I_c', 'I_inv', 'q6', 'q6_loc', 'φ', 'slip/√T', '−σzz/P_h', '−σyy/P_h', 'σzz/σyy',
            'K', '±(sets)', 'K left / right', 'τw/P_h', 'τw/(μpw σw)', 'c_w = τw/(μpw P_h)']
    out = []
    for s in steady + extra + transient:
        r = bins[s.label]
        if not r: continue
        Kse = np.nan
        if s.std is not None and s.wall is None and s.nsets > 1:
            sd = [s.std['stress_zz'][b['row'], 0 if b['side'] == 'L' else -1] for b in r]
            Kse = np.sum(sd) / np.sum([b['Ph'] for b in r]) / math.sqrt(s.nsets)
        KL = wsum([b for b in r if b['side'] == 'L'], 'K'); KR = wsum([b for b in r if b['side'] == 'R'], 'K')
        tau_ok = s.mupw >= MIN_MUPW_TAU or s.wall is not None
        tw = wsum(r, 'tw')
        frac = sliding_fraction(r) if s.wall is not None else np.nan
        out.append((s.label, s.mupw, r[0]['src'], len(r), wsum(r, 'Ic'), wsum(r, 'I'), wsum(r, 'q6'), wsum(r, 'q6l'), wsum(r, 'phi'), wsum(r, 's'),
                    wsum(r, 'szz'), wsum(r, 'syy'), wsum(r, 'szz') / wsum(r, 'syy'), wsum(r, 'K'), Kse, '%.3f / %.3f' % (KL, KR),
                    tw if tau_ok else np.nan, frac, tw / s.mupw if tau_ok else np.nan))
    table(head, out, ['%s', '%g', '%s', '%d', '%.3f', '%.3f', '%.2f', '%.2f', '%.3f', '%.1f', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%s',
                      '%.4f', '%.3f', '%.3f'])
    print('±(sets): the set-to-set scatter of σzz over √sets, summed over the bins as if fully correlated (an upper bound of the '
          'standard error of K); – where σw comes from the contacts or from one set. The checkpoint rows are one set each '
          '(the sixth); the transient rows are shown, never fitted.\n')

    print('## 2. The wall against the bulk at the same height\n')
    print('σzz(wall)/σzz(bulk): −σzz of the wall column over the mean −σzz of the bulk columns |z| ≤ %.1f at the same height; '
          'P_h(wall)/P_h(bulk) likewise; K* = σw/P_h(bulk) = K · P_h(wall)/P_h(bulk); bulk I_c and q6: the bulk columns\' mean '
          'at the wall bins\' heights.\n' % BULK_Z)
    out = []
    for s in steady + extra + transient:
        r, b = bins[s.label], bulk[s.label]
        if not r: continue
        out.append((s.label, wsum(r, 'zzw'), wsum(r, 'pw'), wsum(r, 'K'), wsum(r, 'Kb'), wsum(b, 'Kb'), wsum(b, 'syy'), wsum(b, 'zy'),
                    wsum(r, 'Ib'), wsum(r, 'q6b'), wsum(r, 'Ic'), wsum(r, 'q6')))
    table(['scene', 'σzz(wall)/σzz(bulk)', 'P_h(wall)/P_h(bulk)', 'K', 'K*', 'bulk −σzz/P_h (all bulk bins)', 'bulk −σyy/P_h',
           'bulk σzz/σyy', 'bulk I_c', 'bulk q6', 'wall I_c', 'wall q6'], out,
          ['%s', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%.2f', '%.3f', '%.2f'])

    # ---- correlations
    print('## 3. What K goes with: correlation coefficients over the wall bins (weights P_h) and over the 7 scene means\n')
    def wcorr(a, b, w):
        ok = np.isfinite(a) & np.isfinite(b); a, b, w = a[ok], b[ok], w[ok]
        ma, mb = np.average(a, weights=w), np.average(b, weights=w)
        return np.sum(w * (a - ma) * (b - mb)) / math.sqrt(np.sum(w * (a - ma) ** 2) * np.sum(w * (b - mb) ** 2))
    W = np.array([r['Ph'] for r in fitrows])
    cr = []
    for key, name in (('Ic', 'I_c (wall column)'), ('I', 'I_inv (wall column)'), ('q6', 'q6 (wall column)'), ('q6l', 'q6_local (wall column)'),
                      ('phi', 'φ (wall column)'), ('s', 'slip/√T'), ('slip', 'slip'), ('u', 'u_rms'), ('sxy', 'σxy/P_h (wall column)'),
                      ('syy', '−σyy/P_h (wall column)'), ('depth', '(H − y)/H'), ('mupw', 'μpw'), ('Ib', 'I_c (bulk, same height)'),
                      ('q6b', 'q6 (bulk, same height)'), ('zzb', '−σzz/P_h (bulk, same height)')):
        def val(r):
            if key == 'mupw': return r['scene'].mupw
            if key == 'zzb': return -np.mean(r['scene'].m['stress_zz'][r['row'], r['scene'].bulk]) / r['Phb']
            return r[key]
        a = np.array([val(r) for r in fitrows])
        line = [name]
        for tk in ('K', 'Kb'):
            kk = np.array([r[tk] for r in fitrows])
            am = np.array([wmean([val(r) for r in bins[s.label]], bins[s.label]) for s in steady])
            km = np.array([wsum(bins[s.label], tk) for s in steady])
            line += [wcorr(a, kk, W), np.corrcoef(am, km)[0, 1]]
        cr.append(tuple(line))
    table(['variable', 'K: r bins (%d)' % len(fitrows), 'K: r scenes (%d)' % len(steady), 'K*: r bins', 'K*: r scenes'], cr,
          ['%s', '%+.2f', '%+.2f', '%+.2f', '%+.2f'])

    # ---- K binned
    Iedges = [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 10]
    def Ilab(a, b): return '%.1f–%s' % (a, '%.1f' % b if b < 10 else '')
    for how, key, q, name in (('wall', 'K', 'q6', 'K against the wall column\'s I_c and q6'),
                              ('row', 'Kb', 'q6b', 'K* against the bulk I_c and q6 at the same height')):
        print('## 4%s. %s (force-weighted mean, bins)\n' % ('a' if how == 'wall' else 'b', name))
        qedges = [0, 0.6, 0.8, 0.93, 1.01] if how == 'wall' else [0, 0.2, 0.4, 0.6, 1.01]
        Ik = 'Ic' if how == 'wall' else 'Ib'
        rowsK = []
        for a, b in zip(Iedges[:-1], Iedges[1:]):
            line = [Ilab(a, b)]
            for qa, qb in zip(qedges[:-1], qedges[1:]):
                sel = [r for r in fitrows if a <= r[Ik] < b and qa <= r[q] < qb]
                line.append('%.3f (%d)' % (wsum(sel, key), len(sel)) if sel else '')
            sel = [r for r in fitrows if a <= r[Ik] < b]
            line.append('%.3f (%d)' % (wsum(sel, key), len(sel)) if sel else '')
            rowsK.append(line)
        table(['I_c'] + ['q6 %.2f–%.2f' % (qa, min(qb, 1)) for qa, qb in zip(qedges[:-1], qedges[1:])] + ['all'], rowsK, ['%s'] * 6)

    # ---- laws and leave-one-scene-out
    print('## 5. Laws for the lateral stress ratio, fitted on the %d wall bins of the %d steady profiles (weights P_h)\n' % (len(fitrows), len(steady)))
    print('W: K = σw/P_h(wall column) from the wall column\'s own I_c, q6; B: K* = σw/P_h(bulk) from the bulk columns\' mean I_c '
          'and q6 at the same height; L: a bulk law −σzz/P_h = K*(I_c, q6) fitted on the %d flowing bulk bins (|z| ≤ %.1f) and '
          'averaged over the bulk columns at the wall bin\'s height. ± bins: from the weighted residuals, bins independent; '
          '± jack: jackknife over the leave-one-scene-out fits. rms: over the wall bins (for L: of its K* prediction there). '
          'LOSO: each of the 7 scenes predicted by the fit to the 6 others, error of the scene\'s force-weighted K (W) or K* (B, L).\n'
          % (len(fitbulk), BULK_Z))
    laws = [Law(*l) for l in LAWS]
    summary, loso = [], {}
    for law in laws:
        p, se, raw = law.fit(fitrows, fitbulk)
        loo, errs = [], []
        for g in groups:
            pg, _, rg = law.fit([r for r in fitrows if r['scene'].group != g], [r for r in fitbulk if r['scene'].group != g])
            loo.append(pg)
            f_s = sliding_fraction([r for r in contact_rows if r['scene'].group != g])
            for s in [s for s in steady + extra if s.group == g]:
                rr = bins[s.label]
                if not rr: continue
                pr = law.predict(rg, rr)
                meas = wsum(rr, law.target); pred = wmean(pr, rr)
                Kpred = pred if law.target == 'K' else wmean(pr * np.array([1 / r['pw'] for r in rr]), rr)   # K = K* P_h(bulk)/P_h(wall)
                cw = wsum(rr, 'tw') / s.mupw if (s.mupw >= MIN_MUPW_TAU or s.wall is not None) else np.nan
                errs.append((s.label, meas, pred, 100 * (pred / meas - 1), wsum(rr, 'K'), Kpred, f_s * Kpred, cw,
                             100 * (f_s * Kpred / cw - 1), 'contacts' if s.wall is not None else 'σxz extrapolated'))
        allfit = {}
        for s_ in [s_ for s_ in steady + extra if bins[s_.label]]:
            allfit[s_.label] = wmean(law.predict(raw, bins[s_.label]), bins[s_.label])
        errs = [e + (allfit[e[0]], 100 * (allfit[e[0]] / e[1] - 1)) for e in errs]
        loo = np.array(loo); n = len(groups)
        jack = np.sqrt((n - 1) / n * np.sum((loo - loo.mean(axis=0)) ** 2, axis=0))
        loso[law.id] = errs
        ek = np.array([e[3] for e in errs if e[0] in groups])
        summary.append((law.id, law.text, ('K* = ' if law.target == 'Kb' else 'K = ') + FORMS[law.form][3],
                        ', '.join('%s = %.3f ± %.3f ± %.3f' % (nm, v, a, b) for nm, v, a, b in zip(FORMS[law.form][0], p, se, jack)),
                        rms_resid(law, raw, fitrows), math.sqrt(np.mean(ek ** 2)), np.max(abs(ek))))
    table(['id', 'law', 'form', 'parameters (value ± bins ± jack)', 'rms (bins)', 'LOSO rms %', 'LOSO max |error| %'], summary,
          ['%s', '%s', '%s', '%s', '%.3f', '%.1f', '%.1f'])
    print('Floor: one constant per scene gives rms K = %.3f, rms K* = %.3f over the wall bins (the bin scatter no scene-level law removes).\n'
          % tuple(math.sqrt(sum(r['Ph'] * (r[k] - wsum(bins[r['scene'].label], k)) ** 2 for r in fitrows) / sum(r['Ph'] for r in fitrows)) for k in ('K', 'Kb')))

    print('## 6. K per set of the two checkpoints (σw = −σzz of the wall column; sets 1–4 are the profile\'s sets)\n')
    print('B4, L4: the laws of section 5 fitted on all 7 steady profiles, at each set\'s own bulk I_c and q6 (the sets enter the fit '
          'only through their scene\'s 4-set mean, so the set-to-set change is out of sample).\n')
    fitted_laws = {l.id: (l, l.fit(fitrows, fitbulk)[2]) for l in laws if l.id in ('B0', 'B4', 'L4')}
    out = []
    for g, n, k, kb, ib, qb, nb, w, rows in per_set:
        out.append((g, n, k, kb, ib, qb, nb, 'yes' if w else 'no') + tuple(wmean(fitted_laws[i][0].predict(fitted_laws[i][1], rows), rows) for i in ('B4', 'L4')))
    table(['scene', 'set', 'K', 'K*', 'bulk I_c', 'bulk q6', 'bins', 'wall contacts', 'B4 K*', 'L4 K*'], out,
          ['%s', '%d', '%.3f', '%.3f', '%.3f', '%.2f', '%d', '%s', '%.3f', '%.3f'])
    for g in sorted(set(o[0] for o in out)):
        o = [x for x in out if x[0] == g]
        kb = np.array([x[3] for x in o])
        print('%s: K* over the sets %.3f–%.3f (sd %.3f); correlation with B4 %+.2f, with L4 %+.2f; sd of the B4, L4 predictions %.3f, %.3f.  '
              % (g, kb.min(), kb.max(), kb.std(ddof=1), np.corrcoef(kb, [x[8] for x in o])[0, 1], np.corrcoef(kb, [x[9] for x in o])[0, 1],
                 np.std([x[8] for x in o], ddof=1), np.std([x[9] for x in o], ddof=1)))
    print()

    print('## 7. Leave-one-scene-out per scene\n')
    print('Each scene (with its checkpoint set 6, where it has one) predicted by the law fitted to the other six, at the scene\'s own '
          'DEM I_c and q6. K pred: for W the law; for B and L the predicted K* times P_h(bulk)/P_h(wall) of the scene. '
          'c_w pred = f_s · K pred, f_s the sliding fraction τw/(μpw σw) of the other scenes\' contact bins (μpw ≥ 0.01); '
          'c_w meas = τw/(μpw P_h) of the wall column.\n')
    for lid in ('W0', 'W1', 'W4', 'B1', 'B4', 'L4'):
        law = next(l for l in laws if l.id == lid)
        tgt = 'K' if law.target == 'K' else 'K*'
        print('### %s: %s (%s = %s)\n' % (law.id, law.text, tgt, FORMS[law.form][3]))
        table(['scene', tgt + ' meas', tgt + ' pred', tgt + ' error %', 'K meas', 'K pred', 'c_w pred', 'c_w meas', 'c_w error %', 'τw from',
               tgt + ' fit to all 7', 'error %'],
              loso[lid], ['%s', '%.3f', '%.3f', '%+.1f', '%.3f', '%.3f', '%.3f', '%.3f', '%+.1f', '%s', '%.3f', '%+.1f'])

    # ---- transient check of the recommended law
    print('## 8. The transient profiles (not steady, never fitted) under the laws fitted on all 7 steady scenes\n')
    out = []
    for s in transient:
        rr = bins[s.label]
        if not rr: continue
        line = [s.label, wsum(rr, 'K'), wsum(rr, 'Kb')]
        for lid in ('W0', 'W4', 'B0', 'B1', 'B4', 'L4'):
            law = next(l for l in laws if l.id == lid); _, _, raw = law.fit(fitrows, fitbulk)
            v = wmean(law.predict(raw, rr), rr); ref = line[1] if law.target == 'K' else line[2]
            line.append('%.3f (%+.1f %%)' % (v, 100 * (v / ref - 1)))
        out.append(tuple(line))
    table(['scene', 'K meas', 'K* meas', 'W0 K', 'W4 K', 'B0 K*', 'B1 K*', 'B4 K*', 'L4 K*'], out, ['%s', '%.3f', '%.3f'] + ['%s'] * 6)

    # ---- slip-based law
    print('## 9. Slip-based alternative: wall friction against slip/√T\n')
    print('On the %d contact bins with μpw ≥ 0.01 (the μpw = 0.05 profile, set 6 of μpw = 0.1 and of 0.15): the sliding fraction '
          'f = τw/(μpw σw) (Artoni & Richard\'s μ_eff/μpw) and the continuum\'s wall ratio c_w = τw/(μpw P_h) = f K, each as '
          'A (1 − exp(−x/x0)) and as a + b x with x = slip/√T. LOSO: each of the three scenes predicted from the other two.\n' % len(contact_rows))
    def fit_slip(rows, key, form):
        x = np.array([r['s'] for r in rows]); yv = np.array([r[key] for r in rows]); w = np.array([r['Ph'] for r in rows]); w = w / w.mean()
        model, p0 = ((lambda p, x: p[0] * (1 - np.exp(-x / abs(p[1])))), [1.0, 2.0]) if form == 'exp' else ((lambda p, x: p[0] + p[1] * x), [1.0, 0.0])
        res = least_squares(lambda p: np.sqrt(w) * (model(p, x) - yv), p0)
        s2 = np.sum(res.fun ** 2) / max(len(x) - 2, 1)
        try: se = np.sqrt(np.diag(np.linalg.inv(res.jac.T @ res.jac) * s2))
        except np.linalg.LinAlgError: se = [np.nan, np.nan]
        p = res.x.copy(); p[1] = abs(p[1]) if form == 'exp' else p[1]
        rms = math.sqrt(np.sum(w * (model(res.x, x) - yv) ** 2) / np.sum(w))
        return p, se, rms, (lambda rr, q=res.x: model(q, np.array([r['s'] for r in rr])))
    for r in contact_rows: r['cw'] = r['tw'] / r['scene'].mupw
    cgroups = sorted(set(r['scene'].group for r in contact_rows))
    out = []
    for key, name in (('frac', 'f = τw/(μpw σw)'), ('cw', 'c_w = τw/(μpw P_h)')):
        for form in ('exp', 'lin'):
            p, se, rms, _ = fit_slip(contact_rows, key, form)
            errs = []
            for g in cgroups:
                te = [r for r in contact_rows if r['scene'].group == g]
                _, _, _, pr = fit_slip([r for r in contact_rows if r['scene'].group != g], key, form)
                errs.append('%s %+.1f %%' % (te[0]['scene'].label.replace(' (contacts)', ''), 100 * (wmean(pr(te), te) / wsum(te, key) - 1)))
            pn = ('A', 'x0') if form == 'exp' else ('a', 'b')
            out.append((name, 'A (1 − exp(−x/x0))' if form == 'exp' else 'a + b x',
                        ', '.join('%s = %.4f ± %.4f' % (a, v, e) for a, v, e in zip(pn, p, se)), rms, '; '.join(errs)))
    table(['quantity', 'form', 'parameters (± bins)', 'rms (bins)', 'LOSO error of the scene mean'], out, ['%s', '%s', '%s', '%.3f', '%s'])
    out = []
    for g in cgroups:
        te = [r for r in contact_rows if r['scene'].group == g]
        out.append((te[0]['scene'].label, len(te), wsum(te, 's'), min(r['s'] for r in te), max(r['s'] for r in te),
                    wsum(te, 'frac'), min(r['frac'] for r in te), wsum(te, 'K'), wsum(te, 'cw')))
    table(['contact scene', 'bins', 'slip/√T', 'min', 'max', 'f', 'f min', 'K', 'c_w'], out,
          ['%s', '%d', '%.1f', '%.1f', '%.1f', '%.3f', '%.3f', '%.3f', '%.3f'])
    b26 = [r for r in bins['incline_b26_n4500_l10_mupw0.0001']]
    print('All %d contact bins: f = %.3f (force-weighted). The μpw = 1e-4, β = 26° contacts: f = %.3f at slip/√T = %.1f.\n'
          % (len(contact_rows), sliding_fraction(contact_rows), sliding_fraction(b26), wsum(b26, 's')))

    # ---- bulk
    print('## 10. K in the bulk: flowing bins of the columns |z| ≤ %.1f of the steady profiles\n' % BULK_Z)
    out = []
    for qa, qb, qn in ((0, 0.2, 'q6 < 0.2'), (0.2, 0.6, '0.2 ≤ q6 < 0.6'), (0.6, 0.93, '0.6 ≤ q6 < 0.93'), (0.93, 1.01, 'q6 ≥ 0.93')):
        for a, b in zip(Iedges[:-1], Iedges[1:]):
            sel = [r for r in fitbulk if qa <= r['q6'] < qb and a <= r['Ic'] < b]
            if len(sel) < 3: continue
            zy = np.array([r['zy'] for r in sel]); xy = np.array([r['xy'] for r in sel]); sy = np.array([r['syy'] for r in sel])
            sc = sorted(set(r['scene'].label.replace('_l10', '').replace('b28_', '') for r in sel))
            out.append((qn, Ilab(a, b), len(sel), zy.mean(), zy.std(ddof=1) / math.sqrt(len(sel)), xy.mean(), xy.std(ddof=1) / math.sqrt(len(sel)),
                        sy.mean(), len(sc)))
    table(['bulk q6', 'I_c', 'bins', 'σzz/σyy', '± se', 'σxx/σyy', '± se', '−σyy/P_h', 'scenes'], out,
          ['%s', '%s', '%d', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%d'])
    out = []
    for key, name in (('zy', 'σzz/σyy'), ('xy', 'σxx/σyy')):
        for form in ('I_lin', 'I_q6'):
            I = np.array([r['Ic'] for r in fitbulk]); q = np.array([r['q6'] for r in fitbulk]); v = np.array([r[key] for r in fitbulk])
            p, se, raw = fit_form(form, I, q, np.zeros(len(I)), v, np.ones(len(I)))
            ok = np.isfinite(v) & np.isfinite(I)
            rms = math.sqrt(np.mean((FORMS[form][1](raw, I[ok], q[ok], 0) - v[ok]) ** 2))
            out.append((name, FORMS[form][3], ', '.join('%s = %.3f ± %.3f' % (nm, a, b) for nm, a, b in zip(FORMS[form][0], p, se)), rms))
    table(['ratio', 'form (unweighted, %d bulk bins)' % len(fitbulk), 'parameters (± bins)', 'rms'], out, ['%s', '%s', '%s', '%.3f'])
    out = []
    for s in steady:
        b = bulk[s.label]
        out.append((s.label, len(b), wsum(b, 'Ic'), wsum(b, 'q6'), wsum(b, 'zy'), wsum(b, 'xy'), wsum(b, 'syy'), wsum(bins[s.label], 'Kb'), wsum(bins[s.label], 'K')))
    table(['scene', 'bulk bins', 'I_c', 'q6', 'σzz/σyy', 'σxx/σyy', '−σyy/P_h', 'wall K*', 'wall K'], out,
          ['%s', '%d', '%.3f', '%.2f', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f'])

    # ---- per-bin tables
    if PRINT_BINS:
        print('## 11. Wall-column bins\n')
        for s in steady + extra:
            r = bins[s.label]
            print('### %s (μpw = %g, σw from %s)\n' % (s.label, s.mupw, r[0]['src'] if r else '–'))
            table(['wall', 'y', 'I_c', 'I_inv', 'q6', 'q6_loc', 'φ', 'u_rms', 'slip', '−σzz/P_h', '−σyy/P_h', 'σzz/σyy', 'K', 'K*', 'τw/P_h',
                   'τw/(μpw σw)', 'slip/√T', 'bulk I_c', 'bulk q6'],
                  [(b['side'], b['y'], b['Ic'], b['I'], b['q6'], b['q6l'], b['phi'], b['u'], b['slip'], b['szz'], b['syy'], b['zy'], b['K'],
                    b['Kb'], b['tw'] if (s.mupw >= MIN_MUPW_TAU or s.wall is not None) else np.nan,
                    b['frac'] if s.wall is not None else np.nan, b['s'], b['Ib'], b['q6b']) for b in r],
                  ['%s', '%.1f', '%.3f', '%.3f', '%.2f', '%.2f', '%.3f', '%.3f', '%.2f', '%.3f', '%.3f', '%.3f', '%.3f', '%.3f', '%.4f', '%.3f',
                   '%.1f', '%.3f', '%.2f'])


if __name__ == '__main__':
    main()
