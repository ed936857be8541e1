"""CINE files as sequences of NumPy frames, checked against the independent decoding in
../shared/data/cine/reference.json and, when installed, against pims."""
from __future__ import annotations

import json

import numpy as np
import pytest

import grainwave
from grainwave import video as gv
from conftest import CINE

pytestmark = pytest.mark.skipif(
    not (CINE / "reference.json").exists(), reason=f"no CINE samples at {CINE}"
)

NAMES = ["phantom_v1610.cine", "phantom_v1610_16bpp.cine", "packed_12bpp.cine"]


@pytest.fixture(scope="module")
def ref():
    return json.loads((CINE / "reference.json").read_text())


@pytest.mark.parametrize("name", NAMES)
def test_frames_match_the_reference_decoding(ref, name):
    r = ref[name]
    with gv.open(CINE / name) as v:
        assert len(v) == r["frames"]
        assert v.frame_shape == (r["height"], r["width"])
        assert v.frame_rate == pytest.approx(r["frame_rate"])
        rows = np.arange(r["height"], dtype=np.int64)[:, None]
        for i, pf in enumerate(r["per_frame"]):
            f = v[i]
            assert f.shape == (r["height"], r["width"]) and f.dtype == v.pixel_type
            assert int(f.sum(dtype=np.int64)) == pf["sum"]
            assert int(f[0].sum(dtype=np.int64)) == pf["row0_sum"]
            assert int((rows * f).sum()) == pf["row_weighted_sum"]
            assert int(f.max()) == pf["max"]
        # ROI sums are the same exact integers
        s = v.roi_sums(["full"])
        assert s["sums"].shape == (1, r["frames"])
        assert s["sums"][0].tolist() == [pf["sum"] for pf in r["per_frame"]]


def test_indexing_slicing_iteration_and_times(ref):
    with gv.open(CINE / "phantom_v1610.cine") as v:
        n = len(v)
        assert v.pixel_type == np.uint8
        np.testing.assert_array_equal(v[-1], v[n - 1])
        stack = v[1:5]
        assert stack.shape == (4, *v.frame_shape)
        np.testing.assert_array_equal(stack[0], v[1])
        np.testing.assert_array_equal(v[::2], np.stack([v[0], v[2], v[4]]))
        np.testing.assert_array_equal(v[[3, 0]], np.stack([v[3], v[0]]))
        assert v[5:2].shape == (0, *v.frame_shape)
        frames = list(v)
        assert len(frames) == n
        np.testing.assert_array_equal(frames[2], v[2])
        t = v.times_s
        assert t is not None and t.shape == (n,)
        np.testing.assert_allclose(np.diff(t), 1 / v.frame_rate, rtol=1e-6)
        assert v.get_time(0) == pytest.approx(t[0])
        assert isinstance(v.meta, dict) and v.meta["width"] == v.frame_shape[1]
        with pytest.raises(IndexError, match="frame 6 does not exist"):
            v[6]
        with pytest.raises(IndexError):
            v[-7]
        with pytest.raises(TypeError):
            v["a"]
    with pytest.raises(ValueError, match="closed"):
        v[0]


def test_matches_pims():
    pims = pytest.importorskip("pims")
    for name in NAMES[:2]:
        try:
            p = pims.open(str(CINE / name))
        except Exception as e:  # pims without a CINE reader for this file
            pytest.skip(f"pims cannot read {name}: {e}")
        with gv.open(CINE / name) as v:
            assert len(v) == len(p)
            for i in range(len(v)):
                np.testing.assert_array_equal(v[i], np.asarray(p[i]), err_msg=f"{name} frame {i}")
            assert v.frame_rate == pytest.approx(p.frame_rate)
        p.close()


def test_front_on_a_sample(tmp_path):
    with gv.open(CINE / "phantom_v1610_16bpp.cine") as v:
        r = v.front(["upper=strip:20", "lower=strip:100"], baseline_frames=2, k_sigma=3.0)
        assert set(r) >= {"arrivals", "legs", "series"}
        assert r["series"]["names"] == ["upper", "lower"]
        with pytest.raises(ValueError, match="polarity"):
            v.front(["strip:20", "strip:100"], polarity="up")
        with pytest.raises(ValueError):
            v.roi_sums(["nonsense:1"])
        with pytest.raises(ValueError, match="ROI"):
            v.roi_sums([])


def test_open_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="nosuch.cine"):
        gv.open(tmp_path / "nosuch.cine")
    junk = tmp_path / "junk.cine"
    junk.write_bytes(b"not a movie at all" * 10)
    with pytest.raises(ValueError):
        gv.open(junk)
    truncated = tmp_path / "cut.cine"
    truncated.write_bytes((CINE / "phantom_v1610.cine").read_bytes()[:5000])
    with pytest.raises((ValueError, OSError)):
        v = gv.open(truncated)
        v[len(v) - 1]
