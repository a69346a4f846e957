"""Report hooks of ``drag_decelerating`` kept out of its code hash (harness/contract.py: a
scene's report companion). The scene module holds the hooks that were there when its stored
runs were made; a hook added here re-judges and redraws those runs without re-running them.
"""

from ..drag import cross_code
from . import drag_decelerating as scene


def tier_figure(summaries, out_dir):
    """R_eff/h_ij against Mach: the paper, spf and SWIFT (comparisons.drag.cross_code), drawn
    from this report's runs and the stored SWIFT series; None when no SWIFT run is stored."""
    return cross_code.figure(summaries, scene.Params, out_dir)
