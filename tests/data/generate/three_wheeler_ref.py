#!/usr/bin/python3
"""Independent reference: linear handling + steering (wobble) model of a delta three-wheeler.
E x' = A x,  x = [v, r, phi, phi', delta, delta', (delta_h, delta_h') if k_c>0, (F_f) if sigma>0].
Conventions ISO 8855 (x fwd, y left, z up); phi>0 right side down; delta>0 turns wheel left.
lean = -kappa_f  (1: fork, wheel and steering axis roll with the sprung body; 0: they stay upright).
Options: body_inertia_includes_fork (default True: I_z, I_x already contain the fork/bar at
delta=0, so only the couplings J c, -J s lean are added); steer_camber (default False: the
contract's gamma_f = kappa_f phi; True adds the kinematic camber delta*sin(eps))."""
import sys
import numpy as np

G = 9.80665

def build(p):
    u = p['u']; m = p['m']; ms = p['m_s']; Iz = p['I_z']; Ix = p['I_x']; hr = p['h_r']
    Kp = p['K_phi']; Cp = p['C_phi']
    xf = p['x_f']; Cf = p['C_f']; Cgf = p['Cg_f']; kf = p['kappa_f']
    eps = p['eps']; t = p['t']; s = np.sin(eps); c = np.cos(eps); tn = t * c
    If = p['I_f']; cf = p['c_f']; Ih = p['I_h']; kr = p['k_r']; cr = p['c_r']; kc = p['k_c']
    sig = p['sigma']; tp = p['t_p']; Fz = p['F_z']
    H = p['I_w'] * u / p['R_w'] if p['I_w'] > 0 else 0.0
    lean = -kf
    flex = kc > 0; lag = sig > 0
    names = ['v', 'r', 'phi', 'phid', 'delta', 'deltad']
    if flex: names += ['dh', 'dhd']
    if lag: names += ['F']
    n = len(names); ix = {k: i for i, k in enumerate(names)}
    E = np.zeros((n, n)); A = np.zeros((n, n))
    # front tyre steady force as a row over the states: C*alpha + Cg*gamma
    Fss = np.zeros(n)
    Fss[ix['delta']] += Cf * c                    # heading delta*cos(eps)
    Fss[ix['v']] += -Cf / u                       # contact velocity v + x_f r - t_n delta'
    Fss[ix['r']] += -Cf * xf / u
    Fss[ix['deltad']] += Cf * tn / u
    Fss[ix['phi']] += Cgf * kf                    # gamma = kappa_f phi
    if p.get('steer_camber', False):
        Fss[ix['delta']] += Cgf * s
    Ff = np.zeros(n)
    if lag: Ff[ix['F']] = 1.0
    else: Ff = Fss.copy()
    # rear (body-fixed, unsteered, no lag) wheels
    Fr = np.zeros(n); MzR = np.zeros(n)
    for (x, y, C, Cg, k) in p['rear']:
        row = np.zeros(n); row[ix['v']] = -C / u; row[ix['r']] = -C * x / u; row[ix['phi']] = Cg * k
        Fr += row; MzR += x * row
    Jd = If if flex else If + Ih                  # inertia turning with delta
    Jall = If + Ih
    IzE = Iz + (0.0 if p.get('body_inertia_includes_fork', True) else Jall * c * c)
    IxE = Ix + ms * hr * hr + (0.0 if p.get('body_inertia_includes_fork', True) else Jall * s * s * lean * lean)
    V, R, PH, P, D, DD = (ix[k] for k in names[:6])
    # kinematics
    E[PH, PH] = 1; A[PH, P] = 1
    E[D, D] = 1; A[D, DD] = 1
    # lateral: m(v'+u r) - m_s h_r phi'' = F_f + sum F_rear
    E[V, V] = m; E[V, P] = -ms * hr
    A[V, R] += -m * u; A[V] += Ff + Fr
    # yaw: Iz r' + Jd c delta'' (+ Ih c dh'') - Jall c s lean phi'' = (x_f - t_p) F_f + sum x F + H(s delta' - lean phi')
    E[R, R] = IzE; E[R, DD] = Jd * c; E[R, P] = -Jall * c * s * lean
    A[R] += (xf - tp) * Ff + MzR
    A[R, DD] += H * s; A[R, P] += -H * lean
    # roll: (Ix + m_s h_r^2) phi'' - m_s h_r (v' + u r) - Jall s lean c r' - Jd s lean delta'' (- Ih s lean dh'')
    #       = (m_s g h_r - K_phi) phi - C_phi phi' - lean t_n F_z delta + lean H (r + c delta')
    E[P, P] = IxE; E[P, V] = -ms * hr; E[P, R] = -Jall * s * lean * c; E[P, DD] = -Jd * s * lean
    A[P, R] += ms * hr * u + lean * H
    A[P, PH] += ms * G * hr - Kp; A[P, P] += -Cp
    A[P, D] += -lean * tn * Fz; A[P, DD] += lean * H * c
    # fork: Jd (delta'' + c r' - s lean phi'') = -(t_n + t_p c) F_f + F_z t_n s delta - lean F_z t_n phi
    #        - H (s r + c lean phi') - c_f delta' [- k_c (delta - dh) | rigid: - c_r delta' - k_r delta]
    E[DD, DD] = Jd; E[DD, R] = Jd * c; E[DD, P] = -Jd * s * lean
    A[DD] += -(tn + tp * c) * Ff
    A[DD, D] += Fz * tn * s; A[DD, PH] += -lean * Fz * tn
    A[DD, R] += -H * s; A[DD, P] += -H * c * lean
    if flex:
        HH, HD = ix['dh'], ix['dhd']
        A[DD, DD] += -cf; A[DD, D] += -kc; A[DD, HH] += kc
        E[HH, HH] = 1; A[HH, HD] = 1
        # handlebar: Ih (dh'' + c r' - s lean phi'') = -k_r dh - c_r dh' + k_c (delta - dh)
        E[HD, HD] = Ih; E[HD, R] = Ih * c; E[HD, P] = -Ih * s * lean
        A[HD, HH] += -kr - kc; A[HD, HD] += -cr; A[HD, D] += kc
        E[R, HD] = Ih * c; E[P, HD] = -Ih * s * lean
    else:
        A[DD, DD] += -(cf + cr); A[DD, D] += -kr
    if lag:
        FI = ix['F']
        E[FI, FI] = sig / u; A[FI] = Fss; A[FI, FI] += -1.0
    return E, A, names

def eigs(p):
    E, A, names = build(p)
    lam, vec = np.linalg.eig(np.linalg.solve(E, A))
    order = sorted(range(len(lam)), key=lambda i: (round(lam[i].imag, 9), lam[i].real))
    return lam[order], vec[:, order], names

def label(vec, names, u, lam):
    amp = {'sideslip': abs(vec[names.index('v')]) / u, 'yaw': abs(vec[names.index('r')]) / max(abs(lam), 1e-9),
           'roll': abs(vec[names.index('phi')]), 'steer': abs(vec[names.index('delta')])}
    if 'dh' in names: amp['bar'] = abs(vec[names.index('dh')])
    return max(amp, key=amp.get)

def caseA(u):
    xr = -0.70; m = 680.0
    return dict(u=u, m=m, m_s=630.0, I_z=420.0, I_x=95.0, h_r=0.5, K_phi=17000.0, C_phi=1500.0,
                x_f=1.30, C_f=14000.0, Cg_f=700.0, kappa_f=-1.0,
                rear=[(xr, 0.575, 13000.0, 650.0, 0.0), (xr, -0.575, 13000.0, 650.0, 0.0)],
                I_f=0.30, c_f=3.0, eps=0.35, t=0.070, sigma=0.15, k_c=0.0, I_h=0.30, k_r=60.0,
                c_r=6.0, I_w=0.22, R_w=0.21, t_p=0.0,
                F_z=m * G * (-xr) / (1.30 - xr))   # front static load (x_r < 0)

def caseB(u):
    p = caseA(u); p.update(k_c=2000.0, t_p=0.02); return p

def caseC():
    p = caseA(8.33)
    p.update(m=1e12, m_s=1e12, I_z=1e12, I_x=1e12, K_phi=1e14, eps=0.0, t=0.2, I_w=0.0,
             kappa_f=0.0, I_f=0.3, I_h=0.3, c_f=0.0, c_r=0.0, k_r=0.0, sigma=0.15, C_f=14000.0)
    return p

def show(tag, p):
    lam, vec, names = eigs(p)
    print(f"== {tag}  u = {p['u']} m/s  (states: {', '.join(names)})")
    for k, l in enumerate(lam):
        wn = abs(l); z = -l.real / wn if wn > 0 else float('nan')
        print(f"  {l.real:+.12g} {l.imag:+.12g}j   f={abs(l.imag)/2/np.pi:.6g} Hz  zeta={z:+.5g}  {label(vec[:, k], names, p['u'], l)}")

if __name__ == '__main__':
    opts = {}
    for a in sys.argv[1:]:
        k, v = a.split('='); opts[k] = (v.lower() in ('1', 'true', 'yes'))
    for u in (2.0, 5.0, 8.33, 15.0):
        p = caseA(u); p.update(opts); show('Case A (rigid column)', p)
    for u in (2.0, 5.0, 8.33, 15.0):
        p = caseB(u); p.update(opts); show('Case B (k_c=2000, t_p=0.02)', p)
    p = caseC(); p.update(opts); show('Case C (towed wheel, frame 1e12)', p)
    I, sig, V, C, e, k = 0.6, 0.15, 8.33, 14000.0, 0.2, 0.0
    roots = np.roots([I * sig, I * V + k * sig, k * V + e * e * C, e * C * V])
    lam, _, _ = eigs(p)
    print("  Pacejka cubic roots vs nearest model eigenvalue:")
    for z in sorted(roots, key=lambda z: (z.imag, z.real)):
        near = lam[np.argmin(abs(lam - z))]
        print(f"    cubic {z.real:+.12g} {z.imag:+.12g}j   model {near.real:+.12g} {near.imag:+.12g}j   |diff|={abs(near - z):.2e}")
    # exact constraint version: frame states held at zero -> keep only the steer/tyre rows/cols
    E, A, names = build(p); keep = [names.index(k) for k in ('delta', 'deltad', 'F')]
    lf = np.linalg.eigvals(np.linalg.solve(E[np.ix_(keep, keep)], A[np.ix_(keep, keep)]))
    for z in sorted(lf, key=lambda z: (z.imag, z.real)):
        near = roots[np.argmin(abs(roots - z))]
        print(f"    frame-fixed model {z.real:+.12g} {z.imag:+.12g}j   |diff to cubic|={abs(near - z):.2e}")
