"""2-D/3-D scenarios from Python: the experiment of `grainwave run` (sensors, front, records)."""
from __future__ import annotations

import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import grainwave

R = 1e-3
COLS, ROWS = 3, 24


def lattice(tmp_path, extra="", output=""):
    """Glass disks on a square lattice, touching, pushed from below by a piston at 0.1 m/s."""
    rows = ["x,y,r"] + [
        f"{(2 * c + 1) * R},{(2 * k + 1) * R},{R}" for k in range(ROWS) for c in range(COLS)
    ]
    (tmp_path / "lattice.csv").write_text("\n".join(rows) + "\n")
    top = (ROWS - 4) * COLS + 1  # a disk of the middle column, near the top
    path = tmp_path / "lattice.toml"
    path.write_text(f"""
[simulation]
dimension = 2
duration = 2.5e-4

[materials.glass]
young_modulus = 63e9
poisson_ratio = 0.23
density = 2500.0

[[species]]
name = "bead"
shape = "disk"
material = "glass"
radius = 1e-3
length = 2e-3

[[walls]]
name = "piston"
point = [0.0, 0.0]
normal = [0.0, -1.0]
kind = "velocity"
velocity = [0.0, 0.1]

[contact]
model = "hertz"
tangential = "none"

[particles]
file = "lattice.csv"

[output]
vtk = false
plots = false
{output}

[[sensors]]
name = "top"
kind = "accelerometer"
particle = {top}
axis = [0.0, 1.0]

[record]
rate = 1e6
pre_samples = 20
post_samples = 150

[front]
wall = "piston"
width = 2e-3
{extra}
""")
    return path


def test_packing_run_measures_the_front_and_writes_loadable_records(tmp_path):
    sc = grainwave.Scenario(lattice(tmp_path))
    assert sc.dimension == 2
    run = sc.run(out=tmp_path / "run", progress=False)
    s = run.summary
    assert run.dimension == 2 and s["steps"] > 0
    for key in ("description", "timestep_s", "energy", "walls", "wave", "records", "provenance"):
        assert key in s, key
    # the same dict as summary.json of the folder
    on_disk = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert on_disk["records"] == s["records"] and on_disk["steps"] == s["steps"]
    # the front through columns of touching glass disks (2-D contacts: close to linear)
    v = s["wave"]["speed_m_per_s"]
    assert v is not None and 500 < v < 6000, s["wave"]
    # the records: absolute paths in the run folder, read back as a Record
    assert run.records and all(os.path.isfile(p) for p in run.records)
    npz = [p for p in run.records if p.endswith(".npz")]
    assert npz == [str(tmp_path / "run" / "records" / "record_1000000Hz.npz")]
    rec = grainwave.signal.read_record(npz[0])
    t = np.asarray(rec.t_s)
    assert rec.channel_names == ["top"] and rec.fs_hz == pytest.approx(1e6)
    assert 100 < t.size <= 170 and 0 < rec.n_pretrigger <= 20
    assert t[rec.n_pretrigger] == 0.0 and np.all(np.diff(t) > 0)
    assert np.asarray(rec.channels).shape[-1] == t.size or np.asarray(rec.channels).shape[0] == t.size
    assert np.all(np.isfinite(rec.channels)) and np.ptp(rec.channels) > 0
    # without `out`, the summary is measured but nothing is written
    bare = grainwave.Scenario(lattice(tmp_path)).run(progress=False)
    assert bare.path is None and bare.records == []
    assert bare.summary["wave"]["speed_m_per_s"] == pytest.approx(v)


def test_packing_run_stopped_by_the_callback_leaves_no_folder(tmp_path):
    sc = grainwave.Scenario(lattice(tmp_path))
    seen = []

    def stop(step, total):
        seen.append(step)
        return len(seen) < 3

    with pytest.raises(grainwave.RunInterrupted, match="returned False"):
        sc.run(out=tmp_path / "run", progress=stop)
    assert not (tmp_path / "run").exists()


def test_ctrl_c_interrupts_a_packing_run_without_writing_and_other_threads_run(tmp_path):
    sc = grainwave.Scenario(lattice(tmp_path), set={"simulation.duration": 10.0})
    ticks = []
    stop = threading.Event()

    def other():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    th = threading.Thread(target=other)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    out = tmp_path / "interrupted"
    # Python's Ctrl-C handler, even where the test runner was started with SIGINT ignored
    # (a background job of a shell without job control): then Python installs none
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    t0 = time.monotonic()
    th.start()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sc.run(progress=False, out=out)
    finally:
        timer.cancel()
        stop.set()
        th.join()
        signal.signal(signal.SIGINT, previous)
    assert time.monotonic() - t0 < 30
    assert not out.exists()
    # the GIL was released: the other thread kept ticking during the run
    assert len([t for t in ticks if t0 + 0.1 < t < t0 + 0.45]) >= 3


def test_packing_run_matches_the_command_line(cli, tmp_path):
    sc = lattice(tmp_path)
    cli("run", sc, "--out", tmp_path / "cli", "-q")
    grainwave.Scenario(sc).run(out=tmp_path / "py", progress=False)
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("cli", "py"))
    for s in (a, b):
        for k in ("wall_seconds", "particle_steps_per_second", "provenance"):
            s.pop(k, None)
    # the same run; the summaries agree to round-off (the CLI binary and the extension
    # are separate builds)
    assert a.keys() == b.keys() and a["records"] == b["records"] and a["steps"] == b["steps"]
    for k in ("wave", "energy"):
        for key, x in a[k].items():
            if key == "max_relative_drift":  # a ratio of tiny differences
                assert b[k][key] == pytest.approx(x, rel=1e-3), (k, key)
            elif isinstance(x, float):
                assert b[k][key] == pytest.approx(x, rel=1e-8, abs=1e-30), (k, key)
            else:
                assert b[k][key] == x, (k, key)
    ra = grainwave.signal.read_record(tmp_path / "cli" / a["records"][0])
    rb = grainwave.signal.read_record(tmp_path / "py" / b["records"][0])
    np.testing.assert_array_equal(np.asarray(ra.t_s), np.asarray(rb.t_s))


def test_render_network_gives_a_polariscope_image_of_a_frame(tmp_path):
    sc = grainwave.Scenario(lattice(tmp_path, output="network = true\nvtk_frames = 25"))
    run = sc.run(out=tmp_path / "run", progress=False)
    net = tmp_path / "run" / "network"
    # frames every 10 µs: at 10 µs the front is in the columns, by 40 µs it has gone
    img, info = grainwave.photoelastic.render_network(net, 1, fringe_value=1e3, width=60)
    assert img.dtype == np.float64 and img.ndim == 2 and img.shape[1] == 60
    # the view: the particles (6 mm × 48 mm) plus 2 % of the longer side on each side
    assert img.shape[0] == pytest.approx(60 * (48.0 * 1.04) / (6.0 + 0.04 * 48.0), abs=2)
    assert info["particles"] == COLS * ROWS and info["contact_forces"] > 0
    assert info["time_s"] == pytest.approx(run.summary["duration_s"] / 25, rel=0.01)
    assert np.all(np.isfinite(img)) and img.min() >= 0.0 and img.max() <= 1.0 + 1e-12
    # dark field: black outside the disks and in the unloaded ones, light in the loaded
    assert img[:, 0].max() == 0.0 and img.max() > 0.1
    # at t = 0 the disks touch without force: the whole dark-field image is black
    rest, info0 = grainwave.photoelastic.render_network(net, 0, fringe_value=1e3, width=60)
    assert info0["time_s"] == 0.0 and rest.shape == img.shape and rest.max() < 1e-9
    rgb, _ = grainwave.photoelastic.render_network(
        net, 1, fringe_value=1e3, width=60, light="white-rgb", polariscope="bright"
    )
    assert rgb.shape == img.shape + (3,) and rgb[:, 0].min() > 0.5  # bright field outside
    with pytest.raises(IndexError, match="out of range"):
        grainwave.photoelastic.render_network(net, 99, fringe_value=1e3)
    with pytest.raises(ValueError, match="polariscope"):
        grainwave.photoelastic.render_network(net, fringe_value=1e3, polariscope="crossed")
    with pytest.raises(ValueError, match="fringe_value"):
        grainwave.photoelastic.render_network(net, fringe_value=-1.0)
    with pytest.raises(FileNotFoundError):
        grainwave.photoelastic.render_network(tmp_path / "nothing", fringe_value=1e3)


def test_render_network_matches_the_command_line(cli, tmp_path):
    iio = pytest.importorskip("imageio.v3")
    sc = grainwave.Scenario(lattice(tmp_path, output="network = true\nvtk_frames = 25"))
    sc.run(out=tmp_path / "run", progress=False)
    net = tmp_path / "run" / "network"
    cli("photoelastic", "render", "--network", net, "--fringe-value", "1e3", "--width", "60",
        "--frames", "1..2", "--bit-depth", "16", "--out", tmp_path / "pe")
    png = iio.imread(tmp_path / "pe" / "frames" / "frame_00001.png").astype(float) / 65535
    img, _ = grainwave.photoelastic.render_network(net, 1, fringe_value=1e3, width=60)
    assert png.shape == img.shape
    np.testing.assert_allclose(img, png, atol=1.0 / 65535)  # the PNG's 16-bit rounding
