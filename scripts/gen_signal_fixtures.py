#!/usr/bin/env python3
"""Golden vectors from SciPy and ObsPy for grainwave-signal's tests.

Rerun (from the repository root):
    python3 -m venv /tmp/venv-signal && /tmp/venv-signal/bin/pip install scipy obspy numpy
    /tmp/venv-signal/bin/python scripts/gen_signal_fixtures.py
Writes crates/grainwave-signal/tests/fixtures/{butter,sta_lta,trigger,aic}.npz (about
200 KB). Versions used are stored in each file under `versions`.
The tests (crates/grainwave-signal/tests/golden.rs) read these files; CI needs no Python.
"""
import os
import numpy as np
import scipy
import scipy.signal as ss
import obspy
from obspy.signal.trigger import classic_sta_lta, recursive_sta_lta, trigger_onset
from obspy.signal.trigger import aic_simple

OUT = os.path.join(os.path.dirname(__file__), "..", "crates", "grainwave-signal", "tests", "fixtures")
os.makedirs(OUT, exist_ok=True)
VERSIONS = np.array([f"numpy {np.__version__}", f"scipy {scipy.__version__}", f"obspy {obspy.__version__}"])
rng = np.random.default_rng(20261213)

# ---------------------------------------------------------------- Butterworth + sosfiltfilt
cases = [
    (1, [0.1], "lowpass"), (2, [0.05], "lowpass"), (3, [0.2], "lowpass"), (4, [0.02], "lowpass"),
    (4, [0.1], "lowpass"), (5, [0.4], "lowpass"), (6, [0.01], "lowpass"), (7, [0.3], "lowpass"),
    (8, [0.05], "lowpass"), (10, [0.005], "lowpass"), (4, [0.05], "highpass"), (3, [0.3], "highpass"),
    (1, [0.2], "highpass"), (2, [0.05, 0.2], "bandpass"), (3, [0.1, 0.3], "bandpass"), (4, [0.01, 0.1], "bandpass"),
]
n = 400
t = np.arange(n)
x = np.sin(2 * np.pi * 0.01 * t) + 0.5 * np.sin(2 * np.pi * 0.23 * t) + 0.3 * rng.standard_normal(n) + 2.0
d = dict(x=x, versions=VERSIONS, n_cases=np.int64(len(cases)))
for i, (order, wn, btype) in enumerate(cases):
    sos = ss.butter(order, wn if len(wn) == 2 else wn[0], btype=btype, output="sos")
    d[f"c{i}_order"] = np.int64(order)
    d[f"c{i}_wn"] = np.array(wn, dtype=float)
    d[f"c{i}_btype"] = np.array([btype])
    d[f"c{i}_sos"] = sos
    d[f"c{i}_filtfilt"] = ss.sosfiltfilt(sos, x)
    if i % 4 == 0:
        d[f"c{i}_sosfilt"] = ss.sosfilt(sos, x)
# design with a sampling rate: 20 kHz at 1 MHz, order 4
d["fs_sos"] = ss.butter(4, 20e3, btype="lowpass", fs=1e6, output="sos")
# a short input: length just above the default pad length (order 4 -> 15) and padlen override
short = x[:16]
sos4 = ss.butter(4, 0.1, output="sos")
d["short_x"] = short
d["short_filtfilt"] = ss.sosfiltfilt(sos4, short)
d["padlen5_filtfilt"] = ss.sosfiltfilt(sos4, x[:50], padlen=5)
d["padlen0_filtfilt"] = ss.sosfiltfilt(sos4, x[:50], padlen=0)
# a realistic record: 25,000 samples, 20 kHz low-pass at 1 MHz
rec = np.concatenate([0.01 * rng.standard_normal(5000), np.exp(-np.arange(20000) / 300.0) * np.sin(np.arange(20000) / 40.0)])
rec += 0.01 * rng.standard_normal(25000)
d["rec_x"] = rec[4500:7000].copy()
d["rec_filtfilt"] = ss.sosfiltfilt(d["fs_sos"], d["rec_x"])
np.savez_compressed(os.path.join(OUT, "butter.npz"), **d)

# ---------------------------------------------------------------- STA/LTA
m = 1500
a = rng.standard_normal(m) * 0.1
a[700:760] += np.sin(np.arange(60) / 3.0) * np.exp(-np.arange(60) / 30.0) * 3
a[1100:1200] += rng.standard_normal(100)
d = dict(a=a, versions=VERSIONS)
for nsta, nlta in [(5, 10), (20, 100), (50, 400)]:
    d[f"classic_{nsta}_{nlta}"] = classic_sta_lta(a, nsta, nlta)
    d[f"recursive_{nsta}_{nlta}"] = recursive_sta_lta(a, nsta, nlta)
np.savez_compressed(os.path.join(OUT, "sta_lta.npz"), **d)

# ---------------------------------------------------------------- trigger_onset
b = np.sin(np.arange(0, 5 * np.pi, 0.1))
cf = np.concatenate([b + 1, b + 2.1, b + 0.4, b + 1])
d = dict(cf=cf, versions=VERSIONS)
tcases = [(1.5, 1.0, 50.0, False), (1.5, 1.0, 50.0, True), (1.5, 1.0, 9e99, False), (2.0, 0.5, 9e99, False),
          (0.5, 0.5, 10.0, False), (3.5, 1.0, 9e99, False), (1.0, 2.0, 9e99, False), (2.5, 2.5, 30.0, True)]
for i, (on, off, ml, mld) in enumerate(tcases):
    r = np.array(trigger_onset(cf, on, off, max_len=ml, max_len_delete=mld), dtype=np.int64).reshape(-1, 2)
    d[f"t{i}_params"] = np.array([on, off, ml, 1.0 if mld else 0.0])
    d[f"t{i}_onsets"] = r
d["n_cases"] = np.int64(len(tcases))
# also on a classic STA/LTA characteristic function
c2 = classic_sta_lta(a, 20, 100)
d["cf2"] = c2
d["cf2_onsets"] = np.array(trigger_onset(c2, 3.0, 1.5), dtype=np.int64).reshape(-1, 2)
np.savez_compressed(os.path.join(OUT, "trigger.npz"), **d)

# ---------------------------------------------------------------- AIC (Maeda, obspy aic_simple)
d = dict(versions=VERSIONS)
s = 0.05 * rng.standard_normal(400)
s[250:] += np.sin(np.arange(150) / 5.0) * 1.5
d["aic_x0"] = s
d["aic_y0"] = aic_simple(s)
s1 = rng.standard_normal(37)
d["aic_x1"] = s1
d["aic_y1"] = aic_simple(s1)
d["aic_x2"] = np.array([1.0, 2.0, 4.0])
d["aic_y2"] = aic_simple(d["aic_x2"])
d["aic_x3"] = np.array([1.0, 2.0])
d["aic_y3"] = aic_simple(d["aic_x3"])
d["n_cases"] = np.int64(4)
np.savez_compressed(os.path.join(OUT, "aic.npz"), **d)
print("wrote", OUT)

# ---------------------------------------------------------------- PicoScope-like MATLAB v4 export
# Shaped like PicoScope 6's .mat export (User's Guide 6.1.1.1.2): column vectors A, B
# (single precision), Tstart, Tinterval, Length (double, seconds). Two sin^2 pulses 120 us
# long; B arrives DELAY_S after A; sample interval 1.008 us (a 12-bit 5000A at timebase 66);
# one over-range sample (inf) on B.
import scipy.io as sio
dt = 1.008e-6
n, n_pre = 2500, 500
tt = (np.arange(n) - n_pre) * dt
DELAY_S = 253.5e-6
def pulse(t0, amp):
    u = (tt - t0) / 120e-6
    return np.where((u > 0) & (u < 1), amp * np.sin(np.pi * u) ** 2, 0.0)
A = pulse(-20e-6, 0.8) + 0.002 * rng.standard_normal(n)
B = pulse(-20e-6 + DELAY_S, 0.3) + 0.002 * rng.standard_normal(n)
B[n - 10] = np.inf
sio.savemat(os.path.join(OUT, "picoscope_like.mat"),
            dict(A=A.astype(np.float32), B=B.astype(np.float32), Tstart=np.float64(tt[0]),
                 Tinterval=np.float64(dt), Length=np.float64(n)),
            format="4", oned_as="column")
print("picoscope_like.mat delay", DELAY_S)

# ---------------------------------------------------------------- fits (scipy.optimize.curve_fit)
from scipy.optimize import curve_fit
a = np.exp(rng.uniform(np.log(5.0), np.log(2000.0), 60))
c0, astar = 180.0, 120.0
v_cross = c0 * (1 + a / astar) ** (1 / 6) * (1 + 0.03 * rng.standard_normal(a.size))
v_pow = 95.0 * a ** 0.21 * (1 + 0.03 * rng.standard_normal(a.size))
d = dict(a=a, v_cross=v_cross, v_pow=v_pow, versions=VERSIONS)
p, cov = curve_fit(lambda x, k, b: k * x ** b, a, v_pow, p0=[90.0, 0.2])
d["pow_p"], d["pow_se"] = p, np.sqrt(np.diag(cov))
p, cov = curve_fit(lambda x, k: k * x ** (1 / 6), a, v_pow, p0=[90.0])
d["pow6_p"], d["pow6_se"] = p, np.sqrt(np.diag(cov))
p, cov = curve_fit(lambda x, c, s: c * (1 + x / s) ** (1 / 6), a, v_cross, p0=[170.0, 100.0])
d["cross_p"], d["cross_se"] = p, np.sqrt(np.diag(cov))
np.savez_compressed(os.path.join(OUT, "fits.npz"), **d)
