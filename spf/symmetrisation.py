"""Pair symmetrisation of the kernel, used identically in the density sum and the forces.

Tittley, Pearce & Couchman 2001 sec. 2 and Thacker et al. 2000:
- ``kernel``:     W_ij = [W(r, h_i) + W(r, h_j)] / 2
- ``arithmetic``: W_ij = W(r, h_ij), h_ij = (h_i + h_j) / 2   (the paper's default)
- ``harmonic``:   h_ij = 2 h_i h_j / (h_i + h_j)
- ``geometric``:  h_ij = sqrt(h_i h_j)
Each expression is symmetric in (i, j) bit for bit (IEEE + and * commute), so pair forces
computed from either side are exact negatives and momentum is conserved to round-off.
For ``kernel`` averaging the viscosity still needs one pair length; it uses the arithmetic mean.
"""

from numba import njit

from .kernels import kernel_dwdr, kernel_dwdr_held, kernel_w

# Floating-point licence of the pair loops: reassociation (so that sums vectorise) and fused
# multiply-adds; results equal a serial sum to round-off (~1e-15 relative), are the same on
# every run and thread count, and may differ at that level between CPUs of different vector
# width. No 'nnan'/'ninf': NaN must propagate so that a numerical breakdown is seen.
# The pair loops also take error_model="numpy" (x/0 gives inf instead of raising): Python's
# ZeroDivisionError check on every division kept loops with divisions scalar.
PAIR_LOOP_FASTMATH = {"reassoc", "contract"}

SYMMETRISATION_KERNEL = 0
SYMMETRISATION_ARITHMETIC = 1
SYMMETRISATION_HARMONIC = 2
SYMMETRISATION_GEOMETRIC = 3

SYMMETRISATIONS = {
    "kernel": SYMMETRISATION_KERNEL,
    "arithmetic": SYMMETRISATION_ARITHMETIC,
    "harmonic": SYMMETRISATION_HARMONIC,
    "geometric": SYMMETRISATION_GEOMETRIC,
}


def symmetrisation_id(name):
    """Return the integer id of a symmetrisation name; an unknown name lists the valid ones."""
    try:
        return SYMMETRISATIONS[name]
    except KeyError:
        raise ValueError(
            f"unknown symmetrisation {name!r}; valid symmetrisations: "
            f"{', '.join(SYMMETRISATIONS)}"
        ) from None


@njit(cache=True, inline="always")
def pair_length(h_i, h_j, symmetrisation):
    """The pair smoothing length h_ij (arithmetic mean for kernel averaging)."""
    if symmetrisation == SYMMETRISATION_HARMONIC:
        return 2.0 * h_i * h_j / (h_i + h_j)
    if symmetrisation == SYMMETRISATION_GEOMETRIC:
        return (h_i * h_j) ** 0.5
    return 0.5 * (h_i + h_j)


@njit(cache=True, inline="always")
def pair_w(r, h_i, h_j, symmetrisation, kernel):
    """Symmetrised kernel value W_ij."""
    if symmetrisation == SYMMETRISATION_KERNEL:
        return 0.5 * (kernel_w(r, h_i, kernel) + kernel_w(r, h_j, kernel))
    return kernel_w(r, pair_length(h_i, h_j, symmetrisation), kernel)


@njit(cache=True, inline="always")
def pair_dwdr(r, h_i, h_j, symmetrisation, kernel):
    """Symmetrised kernel radial derivative dW_ij/dr."""
    if symmetrisation == SYMMETRISATION_KERNEL:
        return 0.5 * (kernel_dwdr(r, h_i, kernel) + kernel_dwdr(r, h_j, kernel))
    return kernel_dwdr(r, pair_length(h_i, h_j, symmetrisation), kernel)


@njit(cache=True, inline="always")
def pair_dwdr_held(r, h_i, h_j, symmetrisation, kernel, hold):
    """pair_dwdr with the TC92 hold switched for this pair (kernels.kernel_df_held)."""
    if symmetrisation == SYMMETRISATION_KERNEL:
        return 0.5 * (kernel_dwdr_held(r, h_i, kernel, hold)
                      + kernel_dwdr_held(r, h_j, kernel, hold))
    return kernel_dwdr_held(r, pair_length(h_i, h_j, symmetrisation), kernel, hold)


@njit(cache=True, inline="always")
def pair_support2(h_i, h_j, symmetrisation):
    """Squared reach of W_ij: W_ij > 0 exactly for r^2 below it, (2 max(h_i, h_j))^2 for
    kernel averaging, (2 h_ij)^2 otherwise (every kernel here is positive for q < 2)."""
    if symmetrisation == SYMMETRISATION_KERNEL:
        h = h_i if h_i > h_j else h_j
    else:
        h = pair_length(h_i, h_j, symmetrisation)
    return 4.0 * h * h
