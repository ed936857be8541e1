"""Writes N synthetic sensor records as NPY files for bench/tof-vs-scipy.sh.

Each file is a (3, n) float64 array: row 0 the time relative to the trigger [s] (dt = 1 µs,
10 % pretrigger), rows 1 and 2 two accelerometer channels [V]: a 20 kHz Gaussian-windowed
pulse at 2 ms and at 2 ms + 0.1 ms (10 cm at 1000 m/s), amplitude from 0.1 to 1 V, plus
white noise of 1 mV, seeded per file. With FORMAT=npz, the same records as grainwave
sensor-record NPZ files (`np.savez`: t_s, channel_0, channel_1, channel_names, units, dt_s,
n_pretrigger; docs/formats.md).

    python bench/gen_tof_records.py OUT_DIR [N=1000] [SAMPLES=25000] [FORMAT=npy|npz]
"""
import sys
from pathlib import Path

import numpy as np


def main():
    out = Path(sys.argv[1])
    n_files = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 25000
    fmt = sys.argv[4] if len(sys.argv) > 4 else "npy"
    if fmt not in ("npy", "npz"):
        sys.exit(f"gen_tof_records.py: FORMAT must be npy or npz, not {fmt!r}")
    out.mkdir(parents=True, exist_ok=True)
    dt = 1e-6
    t = (np.arange(n) - n // 10) * dt
    for k in range(n_files):
        rng = np.random.default_rng(k)
        amp = 0.1 + 0.9 * k / max(n_files - 1, 1)
        rows = [t]
        for delay in (2e-3, 2.1e-3):
            x = t - delay
            pulse = amp * np.exp(-((x / 50e-6) ** 2)) * np.cos(2 * np.pi * 20e3 * x)
            rows.append(pulse + 1e-3 * rng.standard_normal(n))
        if fmt == "npy":
            np.save(out / f"wave_{k:04d}.npy", np.array(rows))
        else:
            np.savez(
                out / f"wave_{k:04d}.npz",
                t_s=t,
                channel_0=rows[1],
                channel_1=rows[2],
                channel_names=np.array(["a", "b"]),
                units=np.array(["V", "V"]),
                dt_s=np.array(dt),
                n_pretrigger=np.array(n // 10),
            )


if __name__ == "__main__":
    main()
