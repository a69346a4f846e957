"""Values printed in Tittley, Pearce & Couchman 2001, ApJ 561, 69 (TPC01), with citations.

Transcribed from the OCR/markdown text in seed/000_f7b7b77dd24eb2b6.txt and checked twice against
it. Values are as printed: nothing is rounded, rescaled or "corrected" here. Where the text is
ambiguous or contradicts itself, ``note`` says so. The tests in tests/test_reference_drag.py check
which of these numbers are consistent with each other.

Units are those the paper prints (Mpc, kpc, km/s, K, g/cm^3, dyne, Msun); ``units`` names them.
An ``error`` of None means the paper gives none.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PaperValue:
    """One number from TPC01: its value, the paper's 1-sigma error (None if not given), units,
    citation (section, equation or table), and a note on any ambiguity."""

    name: str
    value: float
    error: float | None
    units: str
    citation: str
    note: str = ""


@dataclass(frozen=True)
class TableRow:
    """One row of TPC01 Table 1 or 2: every column as printed, each as (value, error).

    ``factor`` is the multiplier in the first column: n_hot (Table 1) or rho_hot (Table 2).
    """

    table: int
    mach_label: str
    factor: int
    r_eff_mpc: tuple[float, float]
    r_eff_over_h_clump: tuple[float, float]
    r_eff_over_h_hot: tuple[float, float]
    r_eff_over_h_ij: tuple[float, float]
    citation: str
    note: str = ""

    @property
    def r_eff_mpc_read(self) -> tuple[float, float]:
        """(R_eff, 1-sigma error) [Mpc] as every check reads it: Table 1 as printed, Table 2 with
        the error its ratio columns imply (``TABLE2_R_EFF_ERROR_READ``) for the printed +- 0.1."""
        if self.table == 2:
            return self.r_eff_mpc[0], TABLE2_R_EFF_ERROR_READ
        return self.r_eff_mpc

    @property
    def r_eff_error_note(self) -> str:
        """How the R_eff error was read, for the reference column of a check."""
        if self.table == 2:
            return (f"R_eff error read as +- {TABLE2_R_EFF_ERROR_READ:g} Mpc (printed +- "
                    f"{self.r_eff_mpc[1]:g}; its R_eff/h columns imply ~0.01)")
        return "R_eff error as printed"

    @property
    def mach(self) -> float:
        numerator, _, denominator = self.mach_label.partition("/")
        return float(numerator) / float(denominator or 1)


PAPER_VALUES: dict[str, PaperValue] = {}


def _value(name, value, error, units, citation, note=""):
    if name in PAPER_VALUES:
        raise ValueError(f"duplicate paper value {name!r}")
    PAPER_VALUES[name] = PaperValue(name, value, error, units, citation, note)
    return PAPER_VALUES[name]


# --- Tables 1 and 2 ---------------------------------------------------------------------------
_T1 = "Table 1 (sec. 5.1.2), set 2: number density varied at fixed mass density"
_T2 = "Table 2 (sec. 5.1.3), set 3: mass density varied at fixed particle mass"
_T2_NOTE = ("R_eff error printed '+- 0.1' in every row. Its own ratio columns (R_eff/h_clump, "
            "R_eff/h_hot, R_eff/h_ij, errors of 1-7%) imply 0.004-0.014 Mpc, and '0.12 +- 0.1' "
            "would be an 80% error: '+- 0.01' lost in print or OCR. Kept as printed here; "
            "judged everywhere with TABLE2_R_EFF_ERROR_READ = 0.01 Mpc (TableRow.r_eff_mpc_read).")
# The one convention for Table 2's R_eff errors, used by every row and fit that judges against
# them: +- 0.01 Mpc, the error its R_eff/h columns imply (see _T2_NOTE and the tests).
TABLE2_R_EFF_ERROR_READ = 0.01  # Mpc

TABLE_1 = (
    TableRow(1, "1/3", 1, (0.26, 0.01), (7.1, 0.3), (2.6, 0.1), (3.8, 0.1), _T1),
    TableRow(1, "1/3", 2, (0.20, 0.01), (5.4, 0.3), (2.5, 0.1), (3.4, 0.2), _T1),
    TableRow(1, "1/3", 5, (0.16, 0.01), (4.3, 0.3), (2.7, 0.2), (3.3, 0.2), _T1),
    TableRow(1, "1", 1, (0.19, 0.01), (5.1, 0.2), (1.9, 0.1), (2.8, 0.1), _T1),
    TableRow(1, "1", 2, (0.15, 0.01), (4.0, 0.3), (1.9, 0.1), (2.5, 0.2), _T1),
    TableRow(1, "1", 5, (0.08, 0.005), (2.2, 0.1), (1.4, 0.1), (1.7, 0.1), _T1),
    TableRow(1, "2", 1, (0.14, 0.01), (3.8, 0.3), (1.4, 0.1), (2.0, 0.1), _T1),
    TableRow(1, "2", 2, (0.13, 0.01), (3.5, 0.3), (1.6, 0.1), (2.2, 0.2), _T1),
    TableRow(1, "2", 5, (0.09, 0.005), (2.4, 0.1), (1.5, 0.1), (1.8, 0.1), _T1),
)

TABLE_2 = (
    TableRow(2, "1/3", 1, (0.34, 0.1), (9.0, 0.2), (3.3, 0.1), (4.9, 0.2), _T2, _T2_NOTE),
    TableRow(2, "1/3", 2, (0.32, 0.1), (8.4, 0.1), (4.0, 0.1), (5.4, 0.1), _T2, _T2_NOTE),
    TableRow(2, "1/3", 5, (0.30, 0.1), (8.0, 0.1), (5.1, 0.1), (6.2, 0.1), _T2, _T2_NOTE),
    TableRow(2, "1", 1, (0.17, 0.1), (4.5, 0.1), (1.7, 0.1), (2.5, 0.1), _T2, _T2_NOTE),
    TableRow(2, "1", 2, (0.16, 0.1), (4.4, 0.1), (2.1, 0.1), (2.8, 0.1), _T2, _T2_NOTE),
    TableRow(2, "1", 5, (0.15, 0.1), (4.0, 0.2), (2.5, 0.2), (3.1, 0.2), _T2, _T2_NOTE),
    TableRow(2, "2", 1, (0.14, 0.1), (3.9, 0.1), (1.4, 0.1), (2.1, 0.1), _T2, _T2_NOTE),
    TableRow(2, "2", 2, (0.13, 0.1), (3.5, 0.1), (1.6, 0.1), (2.2, 0.1), _T2, _T2_NOTE),
    TableRow(2, "2", 5, (0.12, 0.1), (3.1, 0.1), (2.0, 0.1), (2.4, 0.1), _T2, _T2_NOTE),
)
# The x1 rows of the two tables should be the same configuration (same n_hot, same rho_hot), but
# the paper does not say they are the same runs. Mach 2 agrees (0.14 and 0.14 Mpc); Mach 1 is
# 0.19 against 0.17, and Mach 1/3 is 0.26 +- 0.01 against 0.34. The tests record this.


TABLE_COLUMNS = ("r_eff_mpc", "r_eff_over_h_clump", "r_eff_over_h_hot", "r_eff_over_h_ij")


def table_reproducibility(column: str) -> float:
    """The paper's own reproducibility of a Table column, relative (1 sigma of one value): the
    x1 rows of Tables 1 and 2 describe one configuration (n_hot and rho_hot both x1) at each of
    the three Mach numbers, so their differences measure how far the paper's own values scatter:
    sigma = rms_k[(a_k - b_k)/mean_k] / sqrt(2) over the three pairs (a difference of two values
    has twice one value's variance)."""
    if column not in TABLE_COLUMNS:
        raise ValueError(f"unknown Table column {column!r}; valid: {', '.join(TABLE_COLUMNS)}")
    differences = []
    for first in TABLE_1:
        if first.factor != 1:
            continue
        second = table_row(2, first.mach_label, 1)
        a, b = getattr(first, column)[0], getattr(second, column)[0]
        differences.append((a - b) / (0.5 * (a + b)))
    return float((sum(d * d for d in differences) / len(differences)) ** 0.5 / 2 ** 0.5)


def table_row(table: int, mach_label: str, factor: int) -> TableRow:
    """The row of Table ``table`` (1 or 2) for Mach ``mach_label`` ("1/3", "1", "2")."""
    rows = {1: TABLE_1, 2: TABLE_2}[table]
    for row in rows:
        if row.mach_label == mach_label and row.factor == factor:
            return row
    raise KeyError((table, mach_label, factor))


# --- Eq. 4 and the sec. 3 estimate -------------------------------------------------------------
EQ4_COEFFICIENT = _value(
    "eq4_coefficient", 2.4, 0.2, "R_eff/h_ij at Mach 1", "eq. 4, sec. 5.1.1",
    "R_eff/h_ij = (2.4 +- 0.2) M^(-1/2), a fit to set 1 (Fig. 2) over 0.2 < M < 2. The paper "
    "says the data are consistent with R_eff bottoming out at 2 h_ij for M > 1.")
EQ4_MACH_EXPONENT = _value("eq4_mach_exponent", -0.5, None, "", "eq. 4, sec. 5.1.1; sec. 6")
EQ4_MACH_RANGE = (0.2, 2.0)  # "For the entire range, 0.2 < M < 2", sec. 5.1.1
EXPECTED_R_EFF_OVER_H_IJ = _value(
    "expected_r_eff_over_h_ij", 2.0, None, "", "eq. 2, sec. 3",
    "R_eff ~ 2 h_ij, from N_clump W(R_eff, h_ij) = W(0, h_hot)")


def eq4_r_eff_over_h_ij(mach: float) -> tuple[float, float]:
    """R_eff/h_ij = (2.4 +- 0.2) M^(-1/2) and its 1-sigma error; TPC01 eq. 4 (0.2 < M < 2)."""
    scale = mach ** EQ4_MACH_EXPONENT.value
    return EQ4_COEFFICIENT.value * scale, EQ4_COEFFICIENT.error * scale


# --- Set-up (sec. 2 and sec. 4) ------------------------------------------------------------------
N_HOT_PARTICLES = _value("n_hot_particles", 13000, None, "", "sec. 4, set 1")
N_CLUMP_PARTICLES = _value("n_clump_particles", 100, None, "", "sec. 4, set 1")
CLUMP_MASS = _value("clump_mass", 2e11, None, "Msun", "sec. 4, set 1")
BOX_SIZE = _value("box_size", 2.0, None, "Mpc", "sec. 4", "periodic")
HOT_DENSITY = _value("hot_density", 2e-28, None, "g/cm^3", "sec. 4, set 1")
DENSITY_CONTRAST = _value("density_contrast", 100, None, "", "sec. 4, set 1",
                          "the hot media are '1/100 as dense as the cold clumps'")
CLUMP_TEMPERATURE = _value("clump_temperature", 1e4, None, "K", "sec. 4")
HOT_TEMPERATURE_LOW = _value("hot_temperature_low", 1e7, None, "K", "sec. 4")
HOT_TEMPERATURE_HIGH = _value("hot_temperature_high", 1e8, None, "K", "sec. 4")
ADIABATIC_INDEX = _value("adiabatic_index", 5.0 / 3.0, None, "", "eq. 3")
SOUND_SPEED_LOW = _value(
    "sound_speed_1e7K", 484.0, None, "km/s", "eq. 3, sec. 4",
    "mu is not printed. mu = 0.59 gives 484.6 km/s. 484 and 1529 are consistent with each other "
    "under sqrt(T) scaling only if V_s(1e7 K) is 483.5-483.7 km/s, i.e. mu ~ 0.5925.")
SOUND_SPEED_HIGH = _value("sound_speed_1e8K", 1529.0, None, "km/s", "eq. 3, sec. 4",
                          "mu = 0.59 gives 1532.6 km/s (0.24% high)")
SOUND_SPEED_NOMINAL_LOW = _value("sound_speed_nominal_1e7K", 500.0, None, "km/s", "sec. 4")
SOUND_SPEED_NOMINAL_HIGH = _value("sound_speed_nominal_1e8K", 1500.0, None, "km/s", "sec. 4")
GRAVITATIONAL_SOFTENING = _value("gravitational_softening", 72.0, None, "kpc", "sec. 2")
H_MIN = _value("h_min", 36.0, None, "kpc", "sec. 2 (half the softening); sec. 4, set 1")
CLUMP_RADIUS = _value("clump_radius", 70.0, None, "kpc", "sec. 4", "printed 'R ~ 70 kpc'")
JEANS_LENGTH_LOW = _value(
    "jeans_length_1e7K", 6.0, None, "Mpc", "sec. 4, set 1",
    "definition not given. The isothermal c (pi/(G rho))^(1/2) gives 5.9 and 18.7 Mpc.")
JEANS_LENGTH_HIGH = _value("jeans_length_1e8K", 18.0, None, "Mpc", "sec. 4, set 1")
SET1_VELOCITY_RANGE_LOW_T = ((100.0, 1000.0), (0.2, 2.0))  # km/s and Mach, 1e7 K; sec. 4, set 1
SET1_VELOCITY_RANGE_HIGH_T = ((150.0, 2250.0), (0.1, 1.5))  # km/s and Mach, 1e8 K; sec. 4, set 1
NUMBER_DENSITY_FACTORS = (1, 2, 5)  # sets 2 and 3; sec. 4
# Set 2/3 velocity regimes (sec. 4, set 2): Mach 1/3 = 500 km/s in 1e8 K gas; Mach 1 = 500 km/s
# in 1e7 K gas; Mach 2 = 1000 km/s in 1e7 K gas.
SET2_REGIMES = {"1/3": (500.0, 1e8), "1": (500.0, 1e7), "2": (1000.0, 1e7)}
MODELS_PER_SET = {1: 12, 2: 9, 3: 9, 4: 7, 5: 3, 6: 2}  # sec. 4
TOTAL_MODELS = _value(
    "total_models", 41, None, "", "sec. 4, 'In total, 41 model systems in a total of six sets'",
    "the per-set counts 12+9+9+7+3+2 add up to 42, not 41. Perhaps one run is shared between sets "
    "(e.g. set 5's arithmetic run and a set 1 run); the paper does not say.")

# Set 4 / Fig. 1: clump falling into a cluster halo (sec. 1, Fig. 1 caption, sec. 4).
SET4_GAS_PARTICLE_MASS_LOW_RES = _value("set4_gas_particle_mass_low_res", 7.7e9, None, "Msun",
                                        "sec. 4, set 4; Fig. 1")
SET4_GAS_PARTICLE_MASS_HIGH_RES = _value("set4_gas_particle_mass_high_res", 1.2e9, None, "Msun",
                                         "sec. 4, set 4; Fig. 1")
SET4_DARK_TO_GAS_PARTICLE_MASS = _value("set4_dark_to_gas_particle_mass", 6.5, None, "",
                                        "sec. 4, set 4; Fig. 1")
SET4_CLUMP_PARTICLES_PER_SPECIES = (30, 200)  # low, high resolution; sec. 4, set 4
SET4_HALO_PARTICLES_PER_SPECIES = (15000, 100000)  # low, high resolution; sec. 4, set 4
SET4_CLUMP_GAS_MASS = _value("set4_clump_gas_mass", 2.3e11, None, "Msun", "sec. 1")
SET4_CLUMP_DARK_MASS = _value("set4_clump_dark_mass", 1.5e12, None, "Msun", "sec. 1")
SET4_HALO_MASS = _value("set4_halo_mass", 1e15, None, "Msun", "sec. 1")
SET4_INJECTION_SPEED = _value("set4_injection_speed", 1000.0, None, "km/s", "sec. 4, set 4")
SET4_IMPACT_PARAMETER = _value("set4_impact_parameter", 1.0, None, "Mpc", "sec. 4, set 4")
SET4_START_DISTANCE = _value("set4_start_distance", 3.0, None, "Mpc", "sec. 4, set 4")
SET4_VOLUME_SIZE = _value("set4_volume_size", 30.0, None, "Mpc", "sec. 4, set 4",
                          "isolated boundary conditions")

# --- Set 5: symmetrisation (sec. 5.1.4) --------------------------------------------------------
_S5 = "sec. 5.1.4, set 5: constant-velocity Mach 1 clump"
_S5_NOTE = ("'the speed of sound in the hot medium'. Which medium (1e7 or 1e8 K) is not stated. "
            "docs/design.md reads it as the 1e8 K medium (1529 km/s), where the printed a0 turns "
            "1.0e36 dyne into eq. 4's 2.4 h_ij; the alternative reading (a0 = 1e-10 cm) needs "
            "1e7 K (see reference/drag.py).")
SET5_DRAG_KERNEL = _value("set5_drag_kernel", 1.4e36, None, "dyne", _S5, _S5_NOTE)
SET5_DRAG_ARITHMETIC = _value("set5_drag_arithmetic", 1.0e36, None, "dyne", _S5, _S5_NOTE)
SET5_DRAG_HARMONIC = _value("set5_drag_harmonic", 0.6e36, None, "dyne", _S5, _S5_NOTE)
SET5_RATIO_KERNEL_TO_HARMONIC = _value(
    "set5_ratio_kernel_to_harmonic", 2.4, None, "", "sec. 5.1.4; sec. 6 ('on average 2.4')",
    "1.4/0.6 = 2.33 from the rounded drags; 2.4 lies inside their rounding interval")
SET5_RATIO_KERNEL_TO_ARITHMETIC = _value("set5_ratio_kernel_to_arithmetic", 1.4, None, "",
                                         "sec. 5.1.4")
SET5_EXPECTED_RATIO_KERNEL_TO_HARMONIC = _value(
    "set5_expected_ratio_kernel_to_harmonic", 4.0, None, "", "sec. 5.1.4",
    "'since the drag should scale with R_eff^2, kernel averaging should produce four times as "
    "much drag'. It squares 'almost twice'. With h_hot/h_clump = 2.7 the h_ij ratio is 1.85, "
    "whose square is 3.4. Eq. 1 with A2 is not F ~ R^2 either: with the printed a0 at 1529 km/s "
    "in 1e8 K gas it goes as R^1.7, and the three set-5 drags invert to R_eff = 0.199, 0.163 "
    "and 0.121 Mpc, a kernel/harmonic radius ratio of 1.64 (alternative a0 = 1e-10 cm at "
    "1e7 K: R^1.2, and 0.221, 0.168, 0.110 Mpc, ratio 2.0).")
H_HOT_OVER_H_CLUMP = _value("h_hot_over_h_clump", 2.7, None, "", "sec. 5.1.4")

# --- Set 6: compact vs extended clump (sec. 5.2.2) ---------------------------------------------
_S6 = "sec. 5.2.2, set 6: constant-velocity clump"
_S6_NOTE = ("velocity and symmetrisation not stated ('similar to set 1'). The compact clump's "
            "6.0e35 'found earlier' equals set 5's harmonic drag, not its arithmetic 1.0e36.")
SET6_DRAG_COMPACT = _value("set6_drag_compact", 6.0e35, None, "dyne", _S6, _S6_NOTE)
SET6_DRAG_EXTENDED = _value("set6_drag_extended", 4.2e35, None, "dyne", _S6, _S6_NOTE)
SET6_DRAG_REDUCTION = _value("set6_drag_reduction", 1.0 / 3.0, None, "fraction", _S6,
                             "printed 'which is 1/3 less'; 1 - 4.2/6.0 = 0.30")
SET6_CROSS_SECTION_RATIO = _value("set6_cross_section_ratio", 1.6, None, "", _S6,
                                  "'a cross section that is 60% larger'")
SET6_COMPACT_CORE_DRAG_FACTOR = _value("set6_compact_core_drag_factor", 2.0, None, "", _S6,
                                       "'doubles the drag'; 1.6 x 6.0/4.2 = 2.3")

# --- Remoras and the correlation-function shell (sec. 5.2.1, sec. 6) ---------------------------
REMORAS_MACH_THIRD = _value("remoras_mach_third", 44, None, "particles", "sec. 5.2.1, Fig. 5",
                            "decelerating set-2 runs (data of sec. 5.1.2)")
REMORAS_MACH_1 = _value("remoras_mach_1", 0, None, "particles", "sec. 5.2.1, Fig. 5")
REMORAS_MACH_2 = _value("remoras_mach_2", 0, None, "particles", "sec. 5.2.1, Fig. 5")
SHELL_RADIUS = _value(
    "shell_radius", 70.0, None, "kpc", "sec. 5.2.1, Fig. 6",
    "printed 'just beyond 2h_ij (70 kpc)'. From Table 1 (x1 rows) h_ij = 68 kpc, so 70 kpc is "
    "h_ij and 2h_ij is about 137 kpc. The shell is also placed 'at h_ij' in the same paragraph, "
    "and Fig. 7 puts it halfway between 2h_clump and 2h_hot (about 136 kpc).")
SHELL_OVERABUNDANCE = _value("shell_overabundance", 100.0, None, "", "sec. 5.2.1, Fig. 6",
                             "'overabundant by a factor of 100', '2 orders of magnitude'")
SHELL_WIDTH = _value("shell_width", 10.0, None, "kpc", "sec. 5.2.1, Fig. 6",
                     "'a width of 10 kpc or about 10% of 2h_ij'")
HOT_DENSITY_JUMP_NEAR_CLUMP = _value("hot_density_jump_near_clump", 1.5, None, "",
                                     "sec. 5.2.1 (hydra)")
REMORA_ONSET_MACH = _value("remora_onset_mach", 0.75, None, "", "sec. 6",
                           "printed 'M <~ 3/4'")
REMORA_RADIUS_INCREASE = _value("remora_radius_increase", 2.5, None, "", "sec. 6",
                                "2h_ij -> 2(h_ij + h_hot)")
R_EFF_RATIO_MACH_THIRD_TO_MACH_1 = _value("r_eff_ratio_mach_third_to_mach_1", 1.4, 0.1, "",
                                          "sec. 6 (from Table 1)")
R_EFF_RATIO_MACH_THIRD_TO_MACH_2 = _value("r_eff_ratio_mach_third_to_mach_2", 1.9, 0.1, "",
                                          "sec. 6 (from Table 1)")
ANTIGRAVITY_DRAG_REDUCTION = _value("antigravity_drag_reduction", 2.0, None, "", "sec. 6",
                                    "'reduce the drag by a factor of 2'")
# Sec. 5.1.2 text: "R_eff ~ 3 for the Mach 1/3 tests and 2 for both the Mach 1 and Mach 2
# regimes". The ratio R_eff/h_ij is meant (Table 1's fifth column), not R_eff in Mpc.
TEXT_R_EFF_OVER_H_IJ = {"1/3": 3.0, "1": 2.0, "2": 2.0}

# --- Scaling claims (sec. 5.1.3, sec. 6) -------------------------------------------------------
DRAG_DENSITY_EXPONENT_PHYSICAL = _value("drag_density_exponent_physical", 1.0, None, "exponent",
                                        "sec. 6, 'F ~ rho'")
DRAG_DENSITY_EXPONENT_KERNEL = _value(
    "drag_density_exponent_kernel", 1.0 / 3.0, None, "exponent", "sec. 5.1.3; sec. 6",
    "F ~ rho_hot^(1/3). Follows from R_eff ~ h_ij ~ n_hot^(-1/3) at fixed particle mass.")
DRAG_DENSITY_EXPONENT_ARITHMETIC = _value(
    "drag_density_exponent_arithmetic", 1.0 / 3.0, None, "exponent", "sec. 5.1.3; sec. 6",
    "exact only for h_hot >> h_clump")
DRAG_DENSITY_EXPONENT_GEOMETRIC = _value("drag_density_exponent_geometric", 2.0 / 3.0, None,
                                         "exponent", "sec. 5.1.3; sec. 6")
# Harmonic averaging: "the effect is present over a limited range of h_hot/h_clump" (sec. 6);
# the paper gives no exponent.
R_EFF_NUMBER_DENSITY_EXPONENT = _value("r_eff_number_density_exponent", -1.0 / 3.0, None,
                                       "exponent", "sec. 5.1.3")

# --- Drag law (appendix) -------------------------------------------------------------------------
A0_PRINTED = _value("a0_printed", 1e-9, None, "cm", "appendix, after eq. A4",
                    "the primary reading (docs/design.md); reference/drag.py gives the evidence "
                    "for it and for the alternative a0 = 1e-10 cm")
A0_RANGE = (5e-11, 1e-8)  # cm; appendix ("5e-11 cm (the Bohr radius) ... to 1e-8 cm")
