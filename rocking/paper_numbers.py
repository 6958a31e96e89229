"""The numbers Acikgoz & DeJong (2014) print in Tables 2 and 3, and how the toolkit compares.

Transcribed from the paper's tables (the project's copy, ``shared/paper/tables-2-3.md``; cells
the source copy printed turned by 180 degrees are given as read back there and checked against
the printed averages and Kendall coefficients). :mod:`rocking.paper` compares the records the
toolkit holds with these rows (``rocking paper table2`` and ``5``): a check that can fail where
the toolkit's number is not the paper's.

Units: PGA and a_rms in g, MIV and PGV in m/s, T_m, T_vs and T_p in s, SDM [-] (Eq. 2, the
paper's structure p = 1 rad/s, alpha = 0.15 rad, zeta = 0.05); Table 3's A in m/s, omega in
rad/s, gamma [-], phi in rad, E_p and E_th [-].
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "TABLE2",
    "TABLE2_COUNTERPARTS",
    "TABLE2_IMS",
    "TABLE2_KENDALL",
    "TABLE2_TOLERANCES",
    "TABLE3",
    "TABLE3_COUNTERPARTS",
    "TABLE3_TOLERANCES",
]

#: The IM columns of Table 2, in its order (the keys of rocking.intensity.intensity_measures).
TABLE2_IMS = ("pga_g", "a_rms_g", "miv", "pgv", "tm", "tvs", "tp")

_COLUMNS = ("station", "distance_km", *TABLE2_IMS, "sdm")

#: Table 2's rows by set, ordered by decreasing SDM as printed.
TABLE2: dict[str, list[dict[str, Any]]] = {
    "pulse": [
        dict(zip(_COLUMNS, row))
        for row in (
            ("TCU052 (FN)", 0.2, 0.35, 0.11, 1.37, 1.59, 1.57, 2.20, 7.91, 1.000),
            ("Parachute Test Site (FN)", 0.7, 0.46, 0.16, 1.99, 1.12, 1.11, 1.80, 2.06, 0.890),
            ("New Hall Pico C Rd. (FN)", 7.1, 0.45, 0.17, 1.81, 0.93, 1.56, 2.20, 3.46, 0.716),
            ("Bucharest (NS)", 115, 0.20, 0.09, 1.19, 0.74, 1.63, 1.75, 1.88, 0.410),
            ("Pacoima Dam (FN)", 2.8, 1.23, 0.27, 1.13, 1.12, 0.48, 1.55, 1.54, 0.349),
            ("N. Palm Springs (FN)", 8.2, 0.59, 0.16, 0.52, 0.73, 0.61, 1.05, 1.37, 0.224),
            ("Coyote Lake Dam (FN)", 0.1, 0.71, 0.22, 0.73, 0.52, 0.42, 0.65, 1.09, 0.141),
            ("EC Diff. Array (FN)", 7, 0.35, 0.14, 0.64, 0.71, 0.50, 4.40, 5.75, 0.090),
            ("Site 2 (FP)", 8.0, 0.32, 0.08, 0.28, 0.33, 0.40, 0.55, 0.9, 0.040),  # T_p turned: "6.0"
        )
    ],
    "non-pulse": [
        dict(zip(_COLUMNS, row))
        for row in (
            ("CHY080 (FP)", 2.7, 0.90, 0.20, 1.62, 1.02, 0.85, 0.85, 1.95, 0.51),
            ("Bonds Corner (FN)", 2.7, 0.77, 0.19, 0.84, 0.46, 0.46, 0.55, 1.84, 0.153),
            ("Site 1 (FN)", 5.3, 1.10, 0.17, 0.61, 0.46, 0.35, 0.30, 1.56, 0.118),
            ("Spst Mtn Camera (FP)", 4.3, 0.89, 0.18, 0.50, 0.42, 0.38, 0.75, 0.86, 0.098),
            ("El Centro (NS)", 8.3, 0.32, 0.07, 0.42, 0.36, 0.53, 0.85, 1.92, 0.077),
            ("Century CC North (FP)", 25.7, 0.26, 0.08, 0.27, 0.21, 0.51, 0.60, 0.92, 0.054),
            ("Whitewater Trout F. (FN)", 7.3, 0.49, 0.19, 0.52, 0.35, 0.35, 0.55, 0.64, 0.047),
            ("Anderson Dam (FP)", 2.6, 0.29, 0.11, 0.45, 0.28, 0.56, 0.7, 1.01, 0.045),
            ("Castaic (FP)", 22.6, 0.32, 0.06, 0.25, 0.16, 0.36, 0.35, 0.84, 0.019),
        )
    ],
}

#: The Kendall coefficients of each IM with the SDM that Table 2 prints, by set.
TABLE2_KENDALL: dict[str, dict[str, float]] = {
    "pulse": dict(zip(TABLE2_IMS, (0.03, 0.08, 0.78, 0.82, 0.61, 0.53, 0.61))),
    "non-pulse": dict(zip(TABLE2_IMS, (0.54, 0.54, 0.72, 0.87, 0.14, 0.23, 0.56))),
}

#: The relative tolerance of each Table 2 quantity against the printed value [-], and why. The
#: P695 files and the paper's copies of one record come from differently processed releases:
#: the peaks (PGA, PGV) of the same component agree within about 10 %, the durations and
#: periods (T_m, T_p) within 10 %, while a_rms (over a duration that depends on the record's
#: length) and T_vs (the peak of a spectrum sampled at 0.05 s steps) move by up to 15 %. The SDM
#: integrates the spectrum, about as sensitive as PGV: 10 %.
TABLE2_TOLERANCES: dict[str, float] = {
    "pga_g": 0.10,
    "a_rms_g": 0.15,
    "miv": 0.10,
    "pgv": 0.10,
    "tm": 0.10,
    "tvs": 0.15,
    "tp": 0.10,
    "sdm": 0.10,
}

#: The rows of Table 2 whose record the toolkit holds: (set, station as printed, P695 address,
#: judged, note). A row whose P695 copy is not the paper's component is reported, not judged.
TABLE2_COUNTERPARTS: tuple[tuple[str, str, str, bool, str], ...] = (
    ("pulse", "Parachute Test Site (FN)", "p695:nearfield_pulse:4:a", True, "the same component (fault normal)"),
    (
        "pulse",
        "Site 2 (FP)",
        "p695:nearfield_no_pulse:19:b",
        True,
        ("the same component (fault parallel); P695 files Nahanni Site 2 among its records without a pulse"),
    ),
    ("non-pulse", "Bonds Corner (FN)", "p695:nearfield_no_pulse:16:a", True, "the same component (fault normal)"),
    (
        "non-pulse",
        "Site 1 (FN)",
        "p695:nearfield_no_pulse:18:a",
        False,
        (
            "not the paper's component: the P695 fault-normal copy has PGA 0.85 g and its fault-parallel "
            "one 1.18 g, against the printed 1.10 g; reported, not judged"
        ),
    ),
)

_T3_COLUMNS = ("bin", "station", "distance_km", "pgv", "tp", "A", "omega", "gamma", "phi", "Ep", "Eth")

#: The legible rows of Table 3 (its continuation page).
TABLE3: list[dict[str, Any]] = [
    dict(zip(_T3_COLUMNS, row))
    for row in (
        ("3C", "TCU103", 6.1, 0.62, 8.9, -0.55, 0.82, 2.13, 1.49, 0.24, 0.73),
        ("3C", "EC Array #6", 1.0, 1.10, 3.63, 0.97, 1.68, 2.03, 1.5, 0.04, 0.92),
        ("3C", "Gilroy Historic Bldg.", 13, 0.42, 1.17, 0.35, 4.22, 2.09, 1.62, 0.13, 0.71),
        ("3C", "EC Array #8", 3.8, 0.49, 3.99, 0.42, 1.41, 2.05, 1.87, 0.22, 0.73),
        ("3D", "TCU102", 1.8, 1.13, 3.84, -0.57, 0.79, 2.23, 2.08, 0.73, 0.53),
        ("3D", "EC Array #4", 4.2, 0.77, 4.32, 0.74, 1.48, 1.9, 2.14, 0.07, 0.87),
        ("3D", "EC Array #5", 1.0, 0.91, 3.36, 0.88, 1.67, 1.86, 2.28, 0.07, 0.83),
        ("3D", "TCU101", 2.9, 0.68, 5.54, -0.44, 0.72, 2.15, 2.29, 0.31, 0.7),
        ("3D", "LGPC", 6.1, 1.09, 4.28, -0.87, 1.62, 2.08, 2.53, 0.59, 0.54),
    )
]

#: The tolerance of each fitted quantity of Table 3 against the printed value, and why: the fit
#: is a least-squares optimum of a smooth objective, so on the same component it lands on the
#: printed wavelet to within the copies' difference (PGV within 5 %): |A| and omega relative
#: 5 %, gamma and phi absolute 0.05 (the printed digits), E_p and E_th absolute 0.03 (errors
#: of a fit over a differently processed acceleration record), and the same bin. A is compared
#: in magnitude: its sign is the record's polarity, which the copies need not share.
TABLE3_TOLERANCES: dict[str, tuple[str, float]] = {
    "A": ("relative", 0.05),
    "omega": ("relative", 0.05),
    "gamma": ("absolute", 0.05),
    "phi": ("absolute", 0.05),
    "Ep": ("absolute", 0.03),
    "Eth": ("absolute", 0.03),
}

#: The legible rows of Table 3 whose record the toolkit holds: (station as printed, P695 address).
TABLE3_COUNTERPARTS: tuple[tuple[str, str], ...] = (
    ("EC Array #6", "p695:nearfield_pulse:1:a"),
    ("TCU102", "p695:nearfield_pulse:13:a"),
)
