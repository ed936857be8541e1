"""grainwave.photoelastic.render_disk and invert: a disk with known contact forces rendered,
then inverted, against the tolerances of crates/grainwave-photoelastic/tests/inverse.rs."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import grainwave
from grainwave import photoelastic as pe

R = 5e-3  # disk radius [m]
L = 4e-3  # thickness [m]
F_SIGMA = 180.0  # fringe value [N/m per fringe]
LAMBDA = 532e-9  # wavelength [m]
PIXELS = 105
FIELD = 2.1 / 2.0  # the Rust tests' grid: a square of side 2.1 R
OPTICS = dict(fringe_value=F_SIGMA, wavelength_m=LAMBDA)


def render(noise, seed, **load):
    return pe.render_disk(
        radius_m=R, thickness_m=L, pixels=PIXELS, field=FIELD, supersample=1,
        noise=noise, seed=seed, **OPTICS, **load,
    )


def setup_of(info):
    return dict(
        centre_px=info["centre_px"], radius_px=info["radius_px"], pixel_m=info["pixel_m"],
        thickness_m=L, **OPTICS,
    )


def test_render_disk_gives_the_polariscope_image_of_a_diametric_load():
    p = 2.6 * math.pi * 2 * R * F_SIGMA / 8  # centre fringe order 2.6
    img, info = render(0.0, 1, load_n=p)
    assert img.shape == (PIXELS, PIXELS) and img.dtype == np.float64
    assert np.isfinite(img).all() and 0.0 <= img.min() and img.max() <= 1.0 + 1e-12
    assert info["centre_fringe_order"] == pytest.approx(2.6, rel=1e-9)
    assert info["balanced"]
    assert abs(info["imbalance"]["fx_n"]) < 1e-9 and abs(info["imbalance"]["fy_n"]) < 1e-9
    assert info["centre_px"] == pytest.approx((PIXELS / 2, PIXELS / 2))
    assert info["radius_px"] == pytest.approx(R / info["pixel_m"])
    np.testing.assert_allclose(info["contacts"]["angle_deg"], [90.0, 270.0])
    np.testing.assert_allclose(info["contacts"]["magnitude_n"], [p, p])
    # dark field: outside the disk is dark; the image is symmetric about both axes
    assert img[0, 0] == 0.0
    np.testing.assert_allclose(img, img[::-1, :], atol=1e-9)
    np.testing.assert_allclose(img, img[:, ::-1], atol=1e-9)
    # the same load as contacts renders the same image
    same, _ = render(0.0, 1, contacts=[(90.0, p), (270.0, p, 0.0)])
    np.testing.assert_allclose(same, img, atol=1e-12)
    rgb, _ = render(0.0, 1, load_n=p, light="white-rgb")
    assert rgb.shape == (PIXELS, PIXELS, 3)


def test_render_disk_rejects_bad_input_with_the_library_message():
    with pytest.raises(ValueError, match="load_n"):
        render(0.0, 1)
    with pytest.raises(ValueError, match="not both"):
        render(0.0, 1, load_n=1.0, contacts=[(0, 1)])
    with pytest.raises(ValueError, match=r"contacts\[1\] has 1 values"):
        render(0.0, 1, contacts=[(0, 1), (3,)])
    with pytest.raises(ValueError, match=r"contacts\[0\].*point into the disk"):
        render(0.0, 1, contacts=[(0, 1, 120.0)])
    with pytest.raises(ValueError, match="radius_m"):
        pe.render_disk(load_n=1.0, radius_m=-1.0, thickness_m=L, **OPTICS)
    with pytest.raises(ValueError, match="polariscope"):
        render(0.0, 1, load_n=1.0, polariscope="crossed")
    with pytest.warns(UserWarning, match="not in balance"):
        render(0.0, 1, contacts=[(90.0, 1.0)])


@pytest.mark.parametrize("seed,balance", [(1, "exact"), (2, "penalty"), (3, "free")])
def test_a_diametric_load_is_recovered_from_a_noisy_image(seed, balance):
    p = 2.6 * math.pi * 2 * R * F_SIGMA / 8
    img, info = render(0.05, seed, load_n=p)
    inv = pe.invert(img, contact_angles_deg=[90.0, 270.0], balance=balance, **setup_of(info))
    assert inv["converged"], inv["termination"]
    c = inv["contacts"]
    np.testing.assert_allclose(c["magnitude_n"], [p, p], rtol=0.03)
    assert np.all(np.abs(np.radians(c["alpha_deg"])) < 0.03)
    # honest 1σ: the error is within 5σ, and σ is small
    assert np.all(np.abs(c["magnitude_n"] - p) < 5 * c["sigma_magnitude_n"] + 1e-3 * p)
    assert np.all(c["sigma_magnitude_n"] < 0.02 * p)
    assert inv["rms_residual"] == pytest.approx(0.05, abs=0.005)  # the residual is the noise
    assert inv["well_determined"]
    assert inv["fit"].shape == img.shape
    assert inv["covariance_n2"].shape == (4, 4)
    assert inv["force_unit_n"] == pytest.approx(math.pi * 2 * R * F_SIGMA / 8)


def three_contacts():
    """Three contacts in balance with tangential components (β₃ closes the force balance),
    as (angle_rad, F_n, F_t): the construction of the Rust test."""

    def force(b, fn, ft):
        s, c = math.sin(b), math.cos(b)
        return np.array([-fn * c - ft * s, -fn * s + ft * c])

    c1, c2 = (0.4, 1.9, 0.25), (2.5, 1.4, -0.1)
    ft3 = -(c1[2] + c2[2])
    f12 = force(*c1) + force(*c2)

    def resid(b):
        s, c = math.sin(b), math.cos(b)
        f = f12 + force(b, max(f12[0] * c + f12[1] * s, 0.0), ft3)
        return f[0] * -s + f[1] * c

    lo, hi = 3.5, 5.5
    for _ in range(200):
        m = 0.5 * (lo + hi)
        lo, hi = (lo, m) if resid(lo) * resid(m) <= 0 else (m, hi)
    b3 = 0.5 * (lo + hi)
    c3 = (b3, f12[0] * math.cos(b3) + f12[1] * math.sin(b3), ft3)
    return [c1, c2, c3]


@pytest.mark.parametrize("balance", ["exact", "penalty"])
def test_three_inclined_contacts_are_recovered(balance):
    truth = three_contacts()
    rows = [(math.degrees(b), math.hypot(fn, ft), math.degrees(math.atan2(ft, fn)))
            for b, fn, ft in truth]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # balanced: no warning
        img, info = render(0.05, 7, contacts=rows)
    assert info["balanced"]
    inv = pe.invert(img, contact_angles_deg=[r[0] for r in rows], balance=balance,
                    **setup_of(info))
    assert inv["converged"], inv["termination"]
    c = inv["contacts"]
    mag = np.array([r[1] for r in rows])
    ft = np.array([t[2] for t in truth])
    np.testing.assert_allclose(c["magnitude_n"], mag, rtol=0.03)
    assert np.all(np.abs(c["tangential_n"] - ft) < 0.03 * mag.max())
    assert np.all(np.abs(c["alpha_deg"] - [r[2] for r in rows]) < 2.0)
    if balance == "exact":
        assert inv["parameters"] == 3


def test_invert_takes_contact_points_and_rgb_images():
    p = 1.3
    img, info = render(0.0, 1, load_n=p)
    cx, cy = info["centre_px"]
    r = info["radius_px"]
    # the top and bottom of the rim, in pixels from the top-left corner (rows run down)
    inv = pe.invert(np.dstack([img] * 3), contact_points_px=[(cx, cy - r), (cx, cy + r)],
                    **setup_of(info))
    np.testing.assert_allclose(inv["contacts"]["angle_deg"] % 360, [90.0, 270.0], atol=1e-9)
    np.testing.assert_allclose(inv["contacts"]["magnitude_n"], [p, p], rtol=0.03)


def test_invert_rejects_bad_input():
    img, info = render(0.0, 1, load_n=1.0)
    s = setup_of(info)
    with pytest.raises(ValueError, match="no contacts"):
        pe.invert(img, **s)
    with pytest.raises(ValueError, match="does not lie inside"):
        pe.invert(img, contact_angles_deg=[90, 270], **{**s, "centre_px": (5.0, 5.0)})
    with pytest.raises(ValueError, match="shape"):
        pe.invert(img[0], contact_angles_deg=[90, 270], **s)
    bad = img.copy()
    bad[3, 4] = np.nan
    with pytest.raises(ValueError, match=r"image\[3, 4\]"):
        pe.invert(bad, contact_angles_deg=[90, 270], **s)
    with pytest.raises(ValueError, match="balance"):
        pe.invert(img, contact_angles_deg=[90, 270], balance="soft", **s)
    with pytest.raises(ValueError, match="rim"):
        pe.invert(img, contact_points_px=[(1.0, 1.0)], **s)
    with pytest.raises(ValueError, match="at least one contact"):
        pe.invert(img, contact_angles_deg=[], **s)
    assert grainwave.photoelastic.BALANCES == ("exact", "penalty", "free")


def test_render_disk_and_invert_match_the_command_line(cli, tmp_path):
    iio = pytest.importorskip("imageio.v3")
    contacts = [(math.degrees(b), math.hypot(fn, ft), math.degrees(math.atan2(ft, fn)))
                for b, fn, ft in three_contacts()]
    angles = [c[0] for c in contacts]
    args = ["--radius", R, "--thickness", L, "--fringe-value", F_SIGMA, "--wavelength", LAMBDA,
            "--pixels", PIXELS, "--field", FIELD]
    cli("photoelastic", "disk", *[a for c in contacts for a in ("--contact", ",".join(map(repr, c)))],
        *args, "--bit-depth", "16", "--out", tmp_path / "disk")
    png = iio.imread(tmp_path / "disk" / "disk.png").astype(float) / 65535
    img, info = pe.render_disk(contacts, radius_m=R, thickness_m=L, pixels=PIXELS, field=FIELD,
                               **OPTICS)
    assert png.shape == img.shape
    np.testing.assert_allclose(img, png, atol=1.0 / 65535)  # the PNG's 16-bit rounding
    # invert the CLI's PNG both ways: the same forces
    (cx, cy), rpx = info["centre_px"], info["radius_px"]
    cli("photoelastic", "invert", "--image", tmp_path / "disk" / "disk.png",
        "--centre-px", f"{cx},{cy}", "--radius-px", rpx, "--pixel-size", info["pixel_m"],
        "--thickness", L, "--contacts", ",".join(map(repr, angles)), "--fringe-value", F_SIGMA,
        "--wavelength", LAMBDA, "--out", tmp_path / "inv")
    rows = np.genfromtxt(tmp_path / "inv" / "forces.csv", delimiter=",", names=True)
    inv = pe.invert(png, contact_angles_deg=angles, **setup_of(info))
    np.testing.assert_allclose(inv["contacts"]["normal_n"], rows["normal_n"], rtol=1e-6)
    np.testing.assert_allclose(inv["contacts"]["tangential_n"], rows["tangential_n"],
                               rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(inv["contacts"]["magnitude_n"], [c[1] for c in contacts],
                               rtol=0.03)
