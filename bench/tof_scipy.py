"""The SciPy loop of issue 23's analysis-path benchmark: for each NPY (or sensor-record NPZ) record, a 4th-order
Butterworth low-pass (50 kHz) applied forwards and backwards (`sosfiltfilt`) to both
channels, then the peak (argmax of |x|) of each: what a lab's script does per record.
Prints the records per second on one line (`scipy N records S s R records/s`).

    python bench/tof_scipy.py DIR
"""
import sys
import time
from pathlib import Path

import numpy as np
from scipy.signal import butter, sosfiltfilt


def main():
    files = sorted(Path(sys.argv[1]).glob("*.npy")) or sorted(Path(sys.argv[1]).glob("*.npz"))
    start = time.perf_counter()
    sos = None
    picks = []
    for f in files:
        if f.suffix == ".npz":
            z = np.load(f)
            a = (z["t_s"], z["channel_0"], z["channel_1"])
            dt = float(z["dt_s"])
        else:
            a = np.load(f)
            dt = a[0, 1] - a[0, 0]
        if sos is None:
            sos = butter(4, 50e3, btype="low", fs=1.0 / dt, output="sos")
        ta = np.argmax(np.abs(sosfiltfilt(sos, a[1])))
        tb = np.argmax(np.abs(sosfiltfilt(sos, a[2])))
        picks.append((tb - ta) * dt)
    wall = time.perf_counter() - start
    print(f"scipy {len(files)} records {wall:.3f} s {len(files) / wall:.1f} records/s "
          f"(mean delay {np.mean(picks) * 1e6:.2f} us)")


if __name__ == "__main__":
    main()
