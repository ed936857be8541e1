"""Filters, pickers, records, time of flight and fits against the committed SciPy/ObsPy
fixtures (crates/grainwave-signal/tests/fixtures), against SciPy/ObsPy themselves when they
are installed, and against the `grainwave tof` command line."""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import grainwave
from grainwave import signal as gs
from conftest import FIXTURES

DELAY_S = 253.5e-6  # the B-after-A delay built into picoscope_like.mat


@pytest.fixture(scope="module")
def butter_fx():
    return np.load(FIXTURES / "butter.npz")


def test_butter_and_filters_match_scipy_fixtures(butter_fx):
    d = butter_fx
    x = d["x"]
    for i in range(int(d["n_cases"])):
        order, wn, btype = int(d[f"c{i}_order"]), d[f"c{i}_wn"], str(d[f"c{i}_btype"][0])
        cutoff = tuple(wn) if wn.size == 2 else float(wn[0])
        # normalised frequencies: fs = 2 makes wn the cutoff in "Hz"
        cut = tuple(c for c in cutoff) if isinstance(cutoff, tuple) else cutoff
        sos = gs.butter(order, cut, 2.0, btype=btype)
        np.testing.assert_allclose(sos, d[f"c{i}_sos"], rtol=1e-10, atol=1e-13, err_msg=f"case {i}")
        np.testing.assert_allclose(gs.sosfiltfilt(sos, x), d[f"c{i}_filtfilt"], rtol=1e-9, atol=1e-10)
        if f"c{i}_sosfilt" in d:
            np.testing.assert_allclose(gs.sosfilt(sos, x), d[f"c{i}_sosfilt"], rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(gs.butter(4, 20e3, 1e6), d["fs_sos"], rtol=1e-10, atol=1e-14)
    sos4 = gs.butter(4, 0.1, 2.0)
    np.testing.assert_allclose(gs.sosfiltfilt(sos4, d["short_x"]), d["short_filtfilt"], rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(gs.sosfiltfilt(sos4, x[:50], padlen=5), d["padlen5_filtfilt"], rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(gs.sosfiltfilt(sos4, x[:50], padlen=0), d["padlen0_filtfilt"], rtol=1e-9, atol=1e-10)
    # the tof channel filter is butter + sosfiltfilt
    y = gs.butterworth(d["rec_x"], 1e6, 20e3, order=4)
    np.testing.assert_allclose(y, d["rec_filtfilt"], rtol=1e-9, atol=1e-10)
    # lists and float32 arrays are accepted
    np.testing.assert_allclose(gs.sosfiltfilt(sos4.tolist(), list(x)), gs.sosfiltfilt(sos4, x))


def test_filters_match_scipy_itself():
    ss = pytest.importorskip("scipy.signal")
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.standard_normal(3000))
    for order, cut, btype in [(2, 1e3, "lowpass"), (5, 3e4, "highpass"), (4, (2e3, 4e4), "bandpass")]:
        ref = ss.butter(order, cut, btype=btype, fs=1e5, output="sos")
        sos = gs.butter(order, cut, 1e5, btype=btype)
        np.testing.assert_allclose(sos, ref, rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(gs.sosfiltfilt(sos, x), ss.sosfiltfilt(ref, x), rtol=1e-8, atol=1e-8)
        zi = ss.sosfilt_zi(ref)
        np.testing.assert_allclose(gs.sosfilt_zi(sos), zi, rtol=1e-10, atol=1e-12)
        y, zf = gs.sosfilt(sos, x, zi=zi * x[0])
        yr, zr = ss.sosfilt(ref, x, zi=zi * x[0])
        np.testing.assert_allclose(y, yr, rtol=1e-8, atol=1e-8)
        np.testing.assert_allclose(zf, zr, rtol=1e-8, atol=1e-8)


def test_pickers_match_obspy_fixtures():
    d = np.load(FIXTURES / "sta_lta.npz")
    for nsta, nlta in [(5, 10), (20, 100), (50, 400)]:
        np.testing.assert_allclose(gs.classic_sta_lta(d["a"], nsta, nlta), d[f"classic_{nsta}_{nlta}"], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(gs.recursive_sta_lta(d["a"], nsta, nlta), d[f"recursive_{nsta}_{nlta}"], rtol=1e-9, atol=1e-12)
    t = np.load(FIXTURES / "trigger.npz")
    for i in range(int(t["n_cases"])):
        on, off, ml, mld = t[f"t{i}_params"]
        got = gs.trigger_onset(t["cf"], on, off, max_len=ml, max_len_delete=bool(mld))
        assert got.dtype == np.int64 and got.shape[1] == 2
        np.testing.assert_array_equal(got, t[f"t{i}_onsets"], err_msg=f"case {i}")
    np.testing.assert_array_equal(gs.trigger_onset(t["cf2"], 3.0, 1.5), t["cf2_onsets"])
    a = np.load(FIXTURES / "aic.npz")
    for i in range(int(a["n_cases"])):
        np.testing.assert_allclose(gs.aic_simple(a[f"aic_x{i}"]), a[f"aic_y{i}"], rtol=1e-9, atol=1e-9)


def test_pickers_match_obspy_itself():
    trig = pytest.importorskip("obspy.signal.trigger")
    rng = np.random.default_rng(3)
    a = 0.1 * rng.standard_normal(4000)
    a[2000:2100] += np.sin(np.arange(100) / 4.0) * 2.0
    np.testing.assert_allclose(gs.classic_sta_lta(a, 30, 300), trig.classic_sta_lta(a, 30, 300), rtol=1e-8, atol=1e-10)
    cf = trig.recursive_sta_lta(a, 30, 300)
    np.testing.assert_allclose(gs.recursive_sta_lta(a, 30, 300), cf, rtol=1e-8, atol=1e-10)
    ref = np.array(trig.trigger_onset(cf, 3.0, 1.0), dtype=np.int64).reshape(-1, 2)
    np.testing.assert_array_equal(gs.trigger_onset(cf, 3.0, 1.0), ref)
    np.testing.assert_allclose(gs.aic_simple(a), trig.aic_simple(a), rtol=1e-9, atol=1e-9)


def pulse_trace(n=3000, at=1200, width=200, amp=1.0, seed=1):
    rng = np.random.default_rng(seed)
    x = 0.005 * rng.standard_normal(n)
    u = (np.arange(n) - at) / width
    x += np.where((u > 0) & (u < 1), amp * np.sin(np.pi * u) ** 2, 0.0)
    return x


@pytest.mark.parametrize("kind", ["peak", "fraction", "sta_lta", "recursive_sta_lta", "aic"])
def test_every_picker_finds_the_onset(kind):
    dt = 1e-6
    x = pulse_trace()
    r = gs.pick(x, dt, kind, n_pretrigger=1000)
    assert r["reason"] is None and r["index"] is not None, r
    assert r["time_s"] == pytest.approx((r["index"] - 1000) * dt)
    # onset at 1200, peak at 1300: every picker lands on the rising flank
    assert 1150 < r["index"] < 1310, (kind, r["index"])
    assert r["pulse"]["index"] == pytest.approx(1300, abs=3)


def test_xcorr_pair_times_the_delay():
    dt = 1e-6
    a, b = pulse_trace(seed=1), pulse_trace(at=1200 + 250, seed=2, amp=0.4)
    ra, rb = gs.pick_pair(a, b, dt, "xcorr", n_pretrigger=1000)
    assert (rb["index"] - ra["index"]) == pytest.approx(250, abs=1.5)
    fa, fb = gs.pick_pair(a, b, dt, "fraction", n_pretrigger=1000, fraction=0.5)
    assert (fb["index"] - fa["index"]) == pytest.approx(250, abs=2)
    with pytest.raises(ValueError, match="pick_pair"):
        gs.pick(a, dt, "xcorr")
    with pytest.raises(ValueError, match="same length"):
        gs.pick_pair(a, b[:-1], dt)


def test_bad_signal_input_raises_value_errors():
    x = pulse_trace()
    with pytest.raises(ValueError, match=r"`x`\[5\] is NaN"):
        bad = x.copy()
        bad[5] = np.nan
        gs.sosfiltfilt(gs.butter(2, 0.1, 2.0), bad)
    with pytest.raises(ValueError, match="btype"):
        gs.butter(2, 0.1, 2.0, btype="bandstop")
    with pytest.raises(ValueError, match="two cutoffs|band-pass"):
        gs.butter(2, 0.1, 2.0, btype="bandpass")
    with pytest.raises(ValueError):
        gs.butter(2, 3.0, 2.0)  # above Nyquist
    with pytest.raises(ValueError, match="shape"):
        gs.sosfiltfilt(np.zeros((2, 5)), x)
    with pytest.raises(ValueError, match="dt_s"):
        gs.pick(x, 0.0)
    with pytest.raises(grainwave.ConfigError) as e:
        gs.pick(x, 1e-6, "fraction", fraction=2.0)
    assert "fraction" in str(e.value)
    with pytest.raises(grainwave.ConfigError):
        gs.pick(x, 1e-6, "fraction", no_such_setting=1)
    with pytest.raises(ValueError, match="picker|kind"):
        gs.pick(x, 1e-6, "nonsense")
    with pytest.raises(ValueError, match="window"):
        gs.pick(x, 1e-6, search=(10, 99999))


def test_record_round_trip_and_tof(tmp_path):
    dt, n, pre = 1e-6, 3000, 1000
    a, b = pulse_trace(seed=1), pulse_trace(at=1450, seed=2, amp=0.5)
    rec = gs.Record(np.vstack([a, b]), dt, n_pretrigger=pre, units=["m/s^2", "m/s^2"],
                    sensor_positions_m=[[0, 0, 0], [0.05, 0, 0]])
    assert len(rec) == n and rec.channel_names == ["A", "B"] and rec.fs_hz == pytest.approx(1e6)
    assert rec.t_s[pre] == 0.0 and rec.t_s[0] == pytest.approx(-pre * dt)
    np.testing.assert_array_equal(rec["B"], b)
    np.testing.assert_array_equal(rec[0], a)
    p = tmp_path / "rec.npz"
    rec.write_npz(p)
    back = gs.read_record(p)
    np.testing.assert_array_equal(back.channels, rec.channels)
    r1 = gs.tof(rec, {"picker.kind": "fraction"})
    r2 = gs.tof(p, {"picker": {"kind": "fraction"}})
    assert r1["tof_s"] == pytest.approx(250 * dt, abs=3 * dt)
    assert r1["tof_s"] == r2["tof_s"]
    assert r1["speed_m_per_s"] == pytest.approx(0.05 / r1["tof_s"])
    assert [c["name"] for c in r1["channels"]] == ["A", "B"]
    assert r1["channels"][0]["conditioned"].shape == (n,)
    with pytest.raises(KeyError):
        rec["C"]
    with pytest.raises(ValueError, match="dt_s|interval"):
        gs.Record(np.vstack([a, b]), -1.0)
    with pytest.raises(FileNotFoundError):
        gs.read_record(tmp_path / "nope.csv")
    with pytest.raises(grainwave.ConfigError):
        gs.tof(rec, {"picker.kind": "fraction", "picker.nonsense": 1})


def test_tof_matches_the_command_line(cli, tmp_path):
    mat = FIXTURES / "picoscope_like.mat"
    cli("tof", mat, "--distance-m", 0.05, "--out", tmp_path / "tof", "-q")
    with open(tmp_path / "tof" / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1
    cfg = {"sensors.distance_m": 0.05}
    r = gs.tof(mat, cfg)
    assert r["speed_m_per_s"] == pytest.approx(0.05 / r["tof_s"])
    assert r["tof_s"] == pytest.approx(DELAY_S, rel=0.02)
    for k in ("arrival_a_s", "arrival_b_s", "tof_s", "speed_m_per_s", "peak_a", "peak_b"):
        assert float(rows[0][k]) == pytest.approx(r[k], rel=1e-9, abs=1e-15), k
    batch = gs.tof_batch([mat], cfg, progress=False)
    assert batch["analysed"] == 1 and batch["results"][0]["tof_s"] == r["tof_s"]
    summary = json.loads((tmp_path / "tof" / "summary.json").read_text())
    assert "fits" in summary
    # without a distance the record is skipped with the reason, as in the CLI
    skipped = gs.tof_batch(mat, progress=False)
    assert skipped["results"] == [] and "distance" in skipped["skipped"][0]["reason"]
    with pytest.raises(ValueError, match="distance"):
        gs.tof(mat)


def test_tof_batch_errors(tmp_path):
    with pytest.raises(ValueError, match="no file matches|no record files"):
        gs.tof_batch(str(tmp_path / "*.csv"))
    with pytest.raises(FileNotFoundError):
        gs.tof_batch(tmp_path / "none.csv", config=tmp_path / "missing.toml")


def test_fits_match_curve_fit_fixtures():
    d = np.load(FIXTURES / "fits.npz")
    f = gs.fit(d["a"], d["v_pow"], "power_law")
    vals = [p["value"] for p in f["params"]]
    ses = [p["std_error"] for p in f["params"]]
    np.testing.assert_allclose(vals, d["pow_p"], rtol=1e-5)
    np.testing.assert_allclose(ses, d["pow_se"], rtol=1e-3)
    f6 = gs.fit(d["a"], d["v_pow"], "power_law_fixed")
    assert f6["params"][0]["value"] == pytest.approx(d["pow6_p"][0], rel=1e-6)
    fc = gs.fit(d["a"], d["v_cross"], "crossover")
    np.testing.assert_allclose([p["value"] for p in fc["params"]], d["cross_p"], rtol=1e-4)
    assert 0 < fc["r_squared"] <= 1
    bins = gs.bin(d["a"], d["v_pow"], n_bins=5)
    assert len(bins) == 5 and sum(b["n"] for b in bins) == d["a"].size
    with pytest.raises(ValueError, match="model"):
        gs.fit(d["a"], d["v_pow"], "cubic")
    with pytest.raises(ValueError, match="one speed per amplitude"):
        gs.fit(d["a"], d["v_pow"][:-1])
