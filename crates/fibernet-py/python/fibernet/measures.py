"""The measures of the paper and beyond, computed by the same Rust code as
``fibernet analyze`` (docs/model.md defines each):

- :func:`er_profile`: ring ``E_R = sum E_stretch / sum E_bend`` along the
  long (LA) or short (SA) axis, or in the LA tip cone;
- :func:`zone`: the zone of influence, by the analysis's rule or another
  (``measure``, ``threshold``, ``end``, as a study's zone rules);
- :func:`orientation`: the order parameter ``S`` and its change ``dS``;
- :func:`displacement_zone`: the region where ``|u|`` exceeds a threshold;
- :func:`rheology`: ``G0``, both knees and ``W(10 %)`` of a shear or
  stretch curve.

Each takes a :class:`~fibernet.Result` (analysed with the options given,
as ``fibernet analyze`` would) or the dictionary :func:`analyze` returned.
"""

from __future__ import annotations

import dataclasses
import os
import warnings
from typing import Any, Dict, Optional

import numpy as np

from . import _fibernet

Analysis = Dict[str, Any]


def _arrays(v: Any) -> Any:
    """Lists of numbers as float64 arrays (``None``, an absent value, as
    NaN); the rest as is."""
    if isinstance(v, dict):
        return {k: _arrays(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        if v and all(isinstance(x, (int, float)) or x is None for x in v) and not all(
            isinstance(x, bool) for x in v
        ):
            return np.array([np.nan if x is None else x for x in v], dtype=np.float64)
        return [_arrays(x) for x in v]
    return v


def _f(x: Any) -> float:
    """A float from the analysis: ``None`` (absent) as NaN."""
    return float("nan") if x is None else float(x)


def analyze(result: Any, **options: Any) -> Optional[Analysis]:
    """The analysis of one scene by ``fibernet analyze``'s code, as a
    dictionary: ``analysis_kind`` (``cell``, ``box``, ``fiber``,
    ``sheet``), ``used`` (how ``fibernet analyze`` uses the scene:
    ``pooled``, ``truncated``, or ``excluded: why``; a warning is issued for
    an excluded one), and the measures, numbers per step as float64 arrays
    (``_raw`` holds them as the Rust types give them). ``options`` set any
    analysis option (``rings={"width_um": 5.0}``,
    ``displacement_threshold_um=0.5``; :func:`default_options` lists them);
    an unknown one or one out of range raises ``ValueError``. ``None`` for a
    scene without steps or without a measure (a JSON network). A scene's
    domain check (``domain_check``) needs its twin in the same file and is
    ``None`` here; the stored analysis of a sweep has it."""
    result._check()
    raw = _fibernet.analyze(os.fspath(result.path), result.id, options or None)
    if raw is None:
        return None
    if raw["used"].startswith("excluded"):
        warnings.warn(f"{result.id}: fibernet analyze leaves this scene out ({raw['used']})", stacklevel=2)
    out = _arrays(raw)
    out["_raw"] = raw
    return out


def default_options() -> Dict[str, Any]:
    """The analysis options with their defaults."""
    return _fibernet.default_options()


def _analysis(source: Any, kind: str, options: Dict[str, Any]) -> Analysis:
    if isinstance(source, dict):
        if options:
            raise ValueError(
                "options apply when a measure analyses a result; this is an analysis already: "
                f"call fibernet.analyze(result, {', '.join(options)}=...) instead"
            )
        a: Optional[Analysis] = source
    else:
        a = analyze(source, **options)
    if a is None:
        raise ValueError(f"{source!r} has no analysis (no stored step, or a JSON network)")
    if a["analysis_kind"] != kind:
        raise ValueError(f"this measure needs a {kind} scene, got a {a['analysis_kind']} scene")
    return a


def _step(a: Analysis, step: int) -> int:
    n = len(a["_raw"]["contraction"])
    k = step + n if step < 0 else step
    if not 0 <= k < n:
        raise IndexError(f"step {step} of a scene with {n} analysed steps (0-based)")
    return k


def _short(x: Any) -> str:
    if isinstance(x, np.ndarray):
        return f"array({x.shape[0]})"
    return repr(x)


class _Shown:
    """A repr that shows arrays by their length."""

    def __repr__(self) -> str:
        fields = ", ".join(f"{f.name}={_short(getattr(self, f.name))}" for f in dataclasses.fields(self))  # type: ignore[arg-type]
        return f"{type(self).__name__}({fields})"


_AXES = {"la": "la", "sa": "sa", "la_cone": "la_cone"}


@dataclasses.dataclass(frozen=True, eq=False, repr=False)
class RingProfile(_Shown):
    """Rings from the cell surface outward along one axis at one step:
    bounds (um from the centre), energy sums (pN um), the ring ``E_R``
    (ratio of sums, NaN for an empty ring), the median and mean of the
    per-element ratios, and the element count."""

    axis: str
    step: int
    contraction: float
    r0_um: float
    r_inner_um: np.ndarray
    r_outer_um: np.ndarray
    stretch_pn_um: np.ndarray
    bend_pn_um: np.ndarray
    total_pn_um: np.ndarray
    er: np.ndarray
    er_median: np.ndarray
    er_mean: np.ndarray
    count: np.ndarray

    @property
    def r_mid_over_r0(self) -> np.ndarray:
        """Ring middles over ``r0``."""
        return 0.5 * (self.r_inner_um + self.r_outer_um) / self.r0_um


def er_profile(source: Any, axis: str = "la", step: int = -1, **options: Any) -> RingProfile:
    """The ring ``E_R`` profile along ``axis`` (``"la"``, ``"sa"``, or
    ``"la_cone"``: rings from the surface in the tip cone) at stored step
    ``step``."""
    if axis not in _AXES:
        raise ValueError(f"axis must be one of {sorted(_AXES)}, got {axis!r}")
    a = _analysis(source, "cell", options)
    k = _step(a, step)
    rings = a["_raw"][_AXES[axis]][k]
    col = lambda name: np.array(  # noqa: E731
        [np.nan if r[name] is None else r[name] for r in rings], dtype=np.float64
    )
    stretch, bend = col("stretch"), col("bend")
    count = np.array([r["count"] for r in rings], dtype=np.int64)
    with np.errstate(divide="ignore", invalid="ignore"):
        er = np.where(count > 0, stretch / bend, np.nan)
    return RingProfile(
        axis=axis,
        step=k,
        contraction=float(a["_raw"]["contraction"][k]),
        r0_um=float(a["_raw"]["r0_um"]),
        r_inner_um=col("r_inner"),
        r_outer_um=col("r_outer"),
        stretch_pn_um=stretch,
        bend_pn_um=bend,
        total_pn_um=col("total"),
        er=er,
        er_median=col("median"),
        er_mean=col("mean"),
        count=count,
    )


@dataclasses.dataclass(frozen=True)
class Zone:
    """A zone of influence: its outer edge from the surface (um) and over
    ``r0``, and the rings in it."""

    from_surface_um: float
    r_over_r0: float
    rings: int


def zone(
    source: Any,
    axis: str = "la",
    step: int = -1,
    rule: Optional[Dict[str, Any]] = None,
    **options: Any,
) -> Optional[Zone]:
    """The zone of influence along ``axis`` at step ``step`` (``None``: the
    first ring is not stretching dominated). ``rule``: a zone rule as a
    study gives it, ``{"measure": "ratio_of_sums" | "mean" | "median",
    "threshold": 1.0, "end": "first_failing" | "last_above"}`` (any part);
    without it, the analysis's own zone."""
    if axis not in _AXES:
        raise ValueError(f"axis must be one of {sorted(_AXES)}, got {axis!r}")
    a = _analysis(source, "cell", options)
    k = _step(a, step)
    if rule is None:
        z = a["_raw"]["zone_" + axis][k]
    else:
        z = _fibernet.zone_by(a["_raw"][_AXES[axis]][k], float(a["_raw"]["r0_um"]), rule)
    return None if z is None else Zone(**z)


@dataclasses.dataclass(frozen=True, eq=False, repr=False)
class Orientation(_Shown):
    """Fiber alignment in the LA and SA sectors near the cell at one step:
    the order parameter ``S`` (1: radial, -1: tangential, 0: isotropic),
    its change from the reference state ``dS``, the aligned fraction and
    the angle histograms."""

    step: int
    s_la: float
    s_sa: float
    ds_la: float
    ds_sa: float
    aligned_fraction_la: float
    aligned_fraction_sa: float
    histogram_la: np.ndarray
    histogram_sa: np.ndarray

    @property
    def bin_edges_deg(self) -> np.ndarray:
        """The histograms' bin edges: the fiber angle to the axis, 18 bins
        of 10 degrees over [0, 180)."""
        return np.arange(0.0, 181.0, 10.0)


def orientation(source: Any, step: int = -1, **options: Any) -> Orientation:
    """``S`` and ``dS`` along LA and SA at step ``step``."""
    a = _analysis(source, "cell", options)
    k = _step(a, step)
    (la0, sa0) = a["_raw"]["orientation_initial"]
    (la, sa) = a["_raw"]["orientation"][k]
    return Orientation(
        step=k,
        s_la=_f(la["s"]),
        s_sa=_f(sa["s"]),
        ds_la=_f(la["s"]) - _f(la0["s"]),
        ds_sa=_f(sa["s"]) - _f(sa0["s"]),
        aligned_fraction_la=_f(la["aligned_fraction"]),
        aligned_fraction_sa=_f(sa["aligned_fraction"]),
        histogram_la=np.array(la["histogram"], dtype=np.float64),
        histogram_sa=np.array(sa["histogram"], dtype=np.float64),
    )


@dataclasses.dataclass(frozen=True)
class DisplacementZone:
    """The region where ``|u|`` exceeds the threshold at one step: its
    equivalent radius, its extents along LA and SA, those of the part
    connected to the cell (over ``r0``), and whether it joins two cells."""

    step: int
    equivalent_radius_over_r0: float
    la_extent_over_r0: float
    sa_extent_over_r0: float
    connected_la_over_r0: float
    connected_sa_over_r0: float
    joins_cells: bool


def displacement_zone(source: Any, step: int = -1, **options: Any) -> DisplacementZone:
    """The displacement zone at step ``step`` (threshold and pixel: the
    options ``displacement_threshold_um``, ``pixel_um``)."""
    a = _analysis(source, "cell", options)
    k = _step(a, step)
    z = a["_raw"]["displacement_zone"][k]
    return DisplacementZone(
        step=k,
        equivalent_radius_over_r0=_f(z["equivalent_radius_over_r0"]),
        la_extent_over_r0=_f(z["la_extent_over_r0"]),
        sa_extent_over_r0=_f(z["sa_extent_over_r0"]),
        connected_la_over_r0=_f(z["connected_la_over_r0"]),
        connected_sa_over_r0=_f(z["connected_sa_over_r0"]),
        joins_cells=bool(z["joins_cells"]),
    )


@dataclasses.dataclass(frozen=True, eq=False, repr=False)
class Rheology(_Shown):
    """A box's curve and its fits: strain, stress (Pa), tangent modulus
    (Pa), energy density (J/m^3) per step; ``G0`` (the small-strain
    modulus, Pa), the strains of the energy knee (stretching overtakes
    bending) and of the modulus knee (the tangent reaches ``2 G0``), and
    ``W(10 %)`` (J/m^3); ``None`` where the curve does not reach them."""

    kind: str
    strain: np.ndarray
    stress_pa: np.ndarray
    tangent_modulus_pa: np.ndarray
    energy_density_j_m3: np.ndarray
    g0_pa: float
    g0_fit_max_strain: float
    knee_energy_strain: Optional[float]
    knee_modulus_strain: Optional[float]
    w10_j_m3: Optional[float]
    stretch_dominated_from_start: bool
    bilinear: Optional[Dict[str, Any]]


def rheology(source: Any, **options: Any) -> Rheology:
    """The curve and fits of a ``shear`` or ``stretch`` box."""
    a = _analysis(source, "box", options)
    raw, s = a["_raw"], a["_raw"]["summary"]
    arr = lambda k: np.array([np.nan if x is None else x for x in raw[k]], dtype=np.float64)  # noqa: E731
    return Rheology(
        kind=raw["kind"],
        strain=arr("strain"),
        stress_pa=arr("stress_pa"),
        tangent_modulus_pa=arr("tangent_modulus_pa"),
        energy_density_j_m3=arr("energy_density_j_m3"),
        g0_pa=_f(s["g0"]),
        g0_fit_max_strain=_f(s["g0_fit_max_strain"]),
        knee_energy_strain=s["knee_energy_strain"],
        knee_modulus_strain=s["knee_modulus_strain"],
        w10_j_m3=s["w10"],
        stretch_dominated_from_start=s["stretch_dominated_from_start"],
        bilinear=s.get("bilinear"),
    )


