"""Type stubs of the native module `grainwave._grainwave` (import `grainwave` instead).
Units are SI and are in the names; see docs/python.md."""
from __future__ import annotations

import os
from typing import Any, Callable, Iterator, Mapping, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike[str]]
Progress = Union[None, bool, Callable[[int, int], Any]]
ArrayLike1 = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

class ScenarioError(ValueError):
    """A scenario key or value is not valid."""
    key: str | None
    """the dotted key path, e.g. ``striker.velocity``"""
    location: str | None
    """file:line:column, or the override that caused it"""
    help: str | None
    """what would be valid"""
    message: str

class ConfigError(ValueError):
    """A tof.toml key or a picker keyword argument is not valid."""
    key: str | None
    location: str | None
    help: str | None
    message: str

class SimulationError(RuntimeError):
    """The engine refused the setup or the run went unstable."""

class RunInterrupted(RuntimeError):
    """A progress callback returned False; nothing was written."""

class Scenario:
    """A scenario (the TOML file of ``grainwave run``) with ``--set``-style overrides."""
    def __init__(self, source: PathLike | Mapping[str, Any], set: Mapping[str, Any] | Sequence[str] | None = None) -> None: ...
    @staticmethod
    def load(path: PathLike, set: Mapping[str, Any] | Sequence[str] | None = None) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, name: str | None = None, set: Mapping[str, Any] | Sequence[str] | None = None) -> Scenario: ...
    @staticmethod
    def from_dict(d: Mapping[str, Any], name: str | None = None, set: Mapping[str, Any] | Sequence[str] | None = None) -> Scenario: ...
    def set(self, key: str, value: Any) -> Scenario:
        """Overrides ``key`` (validated at once; raises ScenarioError and leaves the scenario unchanged)."""
    def update(self, mapping: Mapping[str, Any] | Sequence[str]) -> Scenario:
        """Overrides several keys at once, validated together."""
    def copy(self) -> Scenario: ...
    @property
    def sets(self) -> list[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def dimension(self) -> int: ...
    @property
    def notes(self) -> list[str]: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __getitem__(self, key: str) -> Any: ...
    def plan(self, force: bool = False) -> dict[str, Any]:
        """Time step [s], steps, duration [s], sampling, window, warnings, without running."""
    def run(self, progress: Progress = None, out: PathLike | None = None, overwrite: bool = False, force: bool = False, serve: str | None = None) -> Run:
        """Simulates without the GIL; Ctrl-C raises KeyboardInterrupt and writes nothing."""

class Run:
    """A finished run: summary dict and NumPy records."""
    @property
    def summary(self) -> dict[str, Any]:
        """The summary.json of ``grainwave run``."""
    @property
    def dimension(self) -> int: ...
    @property
    def path(self) -> str | None: ...
    @property
    def records(self) -> list[str]:
        """2-D/3-D runs with ``out``: the sensor record files written (records/record_<rate>Hz.npz, .csv); load with grainwave.signal.read_record."""
    @property
    def timeseries(self) -> dict[str, np.ndarray]:
        """Chains: t_s, x_m, v_m_per_s, f_n (frames × beads), x0_m, radius_m, mass_kg, energies [J]."""
    @property
    def t_s(self) -> FloatArray: ...
    @property
    def x_m(self) -> FloatArray: ...
    @property
    def v_m_per_s(self) -> FloatArray: ...
    @property
    def f_n(self) -> FloatArray: ...
    @property
    def arrivals(self) -> dict[str, np.ndarray]:
        """Chains: index, x0_m, arrival_s, peak_s, peak_velocity_m_per_s, peak_contact_force_n, max_velocity_m_per_s, front_s (NaN = none)."""
    @property
    def contacts(self) -> dict[str, Any]:
        """Chains: body_a, body_b (-1 = wall), wall_a, wall_b, touch_s, release_s, duration_s, max_overlap_m, max_force_n, initial."""
    @property
    def walls(self) -> dict[str, Any]:
        """t_s, names, force_n and displacement_m (samples × walls)."""
    @property
    def energy(self) -> dict[str, FloatArray]:
        """t_s, kinetic_j, elastic_j, work_in_j, dissipated_j (and total_j for 2-D/3-D)."""
    @property
    def state(self) -> dict[str, Any]:
        """Final state: t_s, position_m, velocity_m_per_s, force_n, radius_m, mass_kg, species, id."""
    @property
    def resolved_toml(self) -> str: ...
    def write(self, out: PathLike, overwrite: bool = False) -> str: ...

def sweep_rows(
    scenario: Scenario,
    axes: Mapping[str, Any] | Sequence[str] | str,
    progress: Progress = None,
    threads: int | None = None,
    force: bool = False,
    out: PathLike | None = None,
    overwrite: bool = False,
    scale: str = "log",
) -> list[dict[str, Any]]: ...
def slurm_sweep_write(
    scenario: Scenario,
    axes: Mapping[str, Any] | Sequence[str] | str,
    out: PathLike,
    partition: str | None = None,
    time: str | None = None,
    cpus_per_task: int = 1,
    max_parallel: int | None = None,
    sbatch_extra: PathLike | None = None,
    checkpoint_every: str | None = None,
    force: bool = False,
    scale: str = "log",
    binary: PathLike | None = None,
    submit: bool = False,
    resubmit_failed: bool = False,
    overwrite: bool = False,
) -> dict[str, Any]: ...
def sweep_variant_run(dir: PathLike, index: int, threads: int | None = None) -> dict[str, Any]: ...
def sweep_status_rows(dir: PathLike) -> list[dict[str, Any]]: ...
def sweep_collect_rows(dir: PathLike) -> list[dict[str, Any]]: ...

class Record:
    """A triggered multi-channel record; t_s = (i − n_pretrigger)·dt_s [s]."""
    def __init__(
        self,
        channels: npt.ArrayLike,
        dt_s: float,
        n_pretrigger: int = 0,
        names: Sequence[str] | None = None,
        units: Sequence[str] | None = None,
        sensor_positions_m: Sequence[Sequence[float]] | None = None,
        start_unix_s: float | None = None,
    ) -> None: ...
    @property
    def t_s(self) -> FloatArray: ...
    @property
    def channels(self) -> FloatArray: ...
    @property
    def channel_names(self) -> list[str]: ...
    @property
    def units(self) -> list[str]: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def fs_hz(self) -> float: ...
    @property
    def n_pretrigger(self) -> int: ...
    @property
    def sensor_positions_m(self) -> FloatArray | None: ...
    @property
    def start_unix_s(self) -> float | None: ...
    @property
    def over_range(self) -> npt.NDArray[np.uint64]: ...
    @property
    def path(self) -> str | None: ...
    def __len__(self) -> int: ...
    def __getitem__(self, key: int | str) -> FloatArray: ...
    def keys(self) -> list[str]: ...
    def write_npz(self, path: PathLike, compressed: bool = True) -> None: ...
    def write_csv(self, path: PathLike) -> None: ...

def read_record(path: PathLike, default_unit: str = "V") -> Record: ...
def butter(order: int, cutoff_hz: float | tuple[float, float], fs_hz: float, btype: str = "lowpass") -> FloatArray:
    """scipy.signal.butter(order, cutoff_hz, btype, fs=fs_hz, output="sos")."""
def sosfilt_zi(sos: npt.ArrayLike) -> FloatArray: ...
def sosfilt(sos: npt.ArrayLike, x: ArrayLike1, zi: npt.ArrayLike | None = None) -> Any: ...
def sosfiltfilt(sos: npt.ArrayLike, x: ArrayLike1, padlen: int | None = None) -> FloatArray:
    """scipy.signal.sosfiltfilt(sos, x, padtype="odd", padlen=padlen)."""
def butterworth(
    x: ArrayLike1, fs_hz: float, cutoff_hz: float | tuple[float, float], order: int = 4, btype: str = "lowpass", zero_phase: bool = True
) -> FloatArray: ...
def classic_sta_lta(a: ArrayLike1, nsta: int, nlta: int) -> FloatArray: ...
def recursive_sta_lta(a: ArrayLike1, nsta: int, nlta: int) -> FloatArray: ...
def trigger_onset(charfct: ArrayLike1, thres1: float, thres2: float, max_len: float = 9e99, max_len_delete: bool = False) -> npt.NDArray[np.int64]: ...
def aic_simple(a: ArrayLike1) -> FloatArray: ...
def pick(
    x: ArrayLike1,
    dt_s: float,
    kind: str = "fraction",
    *,
    n_pretrigger: int = 0,
    noise: tuple[int, int] | None = None,
    search: tuple[int, int] | None = None,
    **settings: Any,
) -> dict[str, Any]: ...
def pick_pair(
    a: ArrayLike1,
    b: ArrayLike1,
    dt_s: float,
    kind: str = "fraction",
    *,
    n_pretrigger: int = 0,
    noise: tuple[int, int] | None = None,
    search: tuple[int, int] | None = None,
    **settings: Any,
) -> tuple[dict[str, Any], dict[str, Any]]: ...
def tof(record: Record | PathLike, config: PathLike | Mapping[str, Any] | None = None) -> dict[str, Any]: ...
def tof_batch(
    inputs: PathLike | Sequence[PathLike],
    config: PathLike | Mapping[str, Any] | None = None,
    progress: Progress = None,
    *,
    out: PathLike | None = None,
    overwrite: bool = False,
    plots: bool = True,
) -> dict[str, Any]: ...
def pressure(log: PathLike, config: PathLike | Mapping[str, Any] | None = None) -> dict[str, Any]: ...
def picker_names() -> list[str]: ...
def filter_names() -> list[str]: ...
def fit(
    amplitude: ArrayLike1,
    speed: ArrayLike1,
    model: str = "power_law",
    *,
    fixed_exponent: float = ...,
    confidence: float = 0.95,
    amplitude_unit: str = "m/s^2",
) -> dict[str, Any]: ...
def bin(amplitude: ArrayLike1, speed: ArrayLike1, n_bins: int = 8, edges: Sequence[float] | None = None) -> list[dict[str, Any]]: ...

class Video:
    """A movie as a sequence of (height, width) uint8/uint16 frames."""
    def __len__(self) -> int: ...
    def __getitem__(self, key: int | slice | Sequence[int]) -> np.ndarray: ...
    def __iter__(self) -> Iterator[np.ndarray]: ...
    def get_frame(self, i: int) -> np.ndarray: ...
    @property
    def frame_shape(self) -> tuple[int, int]: ...
    @property
    def pixel_type(self) -> np.dtype[Any]: ...
    @property
    def frame_rate(self) -> float | None:
        """Saved frame rate [Hz]."""
    @property
    def times_s(self) -> FloatArray | None:
        """Frame times relative to the trigger [s]."""
    @property
    def timestamps(self) -> FloatArray | None: ...
    def get_time(self, i: int) -> float | None: ...
    @property
    def trigger_index(self) -> int | None: ...
    @property
    def meta(self) -> dict[str, Any]: ...
    @property
    def path(self) -> str: ...
    def roi_sums(self, rois: Sequence[str], frames: tuple[int, int] | slice | None = None) -> dict[str, Any]: ...
    def front(
        self,
        rois: Sequence[str],
        frames: tuple[int, int] | slice | None = None,
        *,
        pixel_scale_m_per_px: float | None = None,
        distances_m: Sequence[float] | None = None,
        pick: str = "start",
        k_sigma: float = 5.0,
        persist: int = 3,
        window: int = 3,
        polarity: str = "rise",
        baseline_frames: int | None = None,
    ) -> dict[str, Any]: ...
    def close(self) -> None: ...
    def __enter__(self) -> Video: ...
    def __exit__(self, *args: Any) -> None: ...

def open_video(
    path: PathLike,
    *,
    linearize_p10: bool = False,
    frame_rate_hz: float | None = None,
    trigger_frame: int | None = None,
    pixel_pitch_m: float | None = None,
) -> Video: ...

def render_network(
    network: PathLike,
    frame: int = 0,
    *,
    fringe_value: float,
    wavelength_m: float = 550e-9,
    polariscope: str = "dark",
    polariser_angle_deg: float = 0.0,
    light: str = "mono",
    i0: float = 1.0,
    width: int = 512,
    height: int | None = None,
    view_m: tuple[float, float, float, float] | None = None,
    margin: float = 0.02,
    supersample: int = 1,
) -> tuple[FloatArray, dict[str, Any]]:
    """A force-network frame through the polariscope: image (h × w, or h × w × 3 RGB; row 0 on top) and info (time_s, pixel_m, x_left_m, y_top_m, scene counts). fringe_value f_σ [N/m per fringe] at wavelength_m [m]."""

def render_disk(
    contacts: Sequence[Sequence[float]] | npt.ArrayLike | None = None,
    *,
    radius_m: float,
    thickness_m: float,
    fringe_value: float,
    load_n: float | None = None,
    wavelength_m: float = 550e-9,
    polariscope: str = "dark",
    polariser_angle_deg: float = 0.0,
    light: str = "mono",
    i0: float = 1.0,
    pixels: int = 256,
    pixel_m: float | None = None,
    field: float = 1.1,
    supersample: int = 2,
    noise: float = 0.0,
    seed: int = 1,
) -> tuple[FloatArray, dict[str, Any]]:
    """One loaded disk through the polariscope (``grainwave photoelastic disk``).

    Load: ``load_n`` (diametric load P [N], top and bottom) or ``contacts``, rows
    (angle_deg, force_n[, alpha_deg]): rim angle [deg] CCW from +x, magnitude [N],
    inclination to the inward normal [deg]. ``radius_m``/``thickness_m``: R, L [m];
    ``fringe_value`` f_σ [N/m per fringe] at ``wavelength_m`` [m]. Image ``pixels`` ×
    ``pixels`` of pixel size ``pixel_m`` [m] (else side ``field``·2R); ``noise`` σ in units
    of ``i0``; pass the same ``supersample`` to :func:`invert`. Returns (image, info): info
    has pixel_m, x_left_m, y_top_m, centre_px,
    radius_px (the inputs of :func:`invert`), contacts (arrays), imbalance, balanced,
    fringe_value_n_per_m, centre_fringe_order. Unbalanced contacts warn (UserWarning).
    """

def invert(
    image: npt.ArrayLike,
    *,
    centre_px: tuple[float, float],
    radius_px: float,
    pixel_m: float,
    thickness_m: float,
    fringe_value: float,
    contact_angles_deg: Sequence[float] | None = None,
    contact_points_px: Sequence[tuple[float, float]] | None = None,
    rim_tolerance: float = 0.05,
    wavelength_m: float = 550e-9,
    polariscope: str = "dark",
    polariser_angle_deg: float = 0.0,
    light: str = "mono",
    i0: float = 1.0,
    balance: str = "exact",
    balance_weight: float = 1.0,
    mask: float = 0.96,
    supersample: int = 1,
) -> dict[str, Any]:
    """Contact forces of one disk from its image (``grainwave photoelastic invert``).

    ``image``: (h, w) gray or (h, w, 3) RGB, in units of ``i0``. ``centre_px`` (x, y) and
    ``radius_px`` in pixels from the top-left corner; ``pixel_m`` [m]; ``thickness_m`` L [m];
    contacts by rim angle [deg] (CCW from +x, y up) or by points [px] on the rim within
    ``rim_tolerance``·R. ``balance`` "exact" | "penalty" | "free". Returns a dict: contacts
    (arrays angle_deg, normal_n, tangential_n, magnitude_n [N], alpha_deg and 1σ sigma_*),
    rms_residual, residual_sigma, converged, termination, evaluations, starts, pixels, rows,
    parameters, force_unit_n [N], imbalance, covariance_n2 [N²], well_determined, fit (image).
    """
