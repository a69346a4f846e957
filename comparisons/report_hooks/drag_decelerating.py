"""Report hooks of scene ``drag_decelerating`` kept out of its code hash (the package's
docstring): the figures drawn from the stored peer records of reference/peers/drag.
"""

from ..drag import cross_code, remora_sensitivity
from ..drag.fixed_rows import REMORA_COUNT_FACTOR
from ..scenes import drag_decelerating as scene
from reference import tittley2001 as paper


def tier_figure(summaries, out_dir):
    """R_eff/h_ij against Mach for the paper, spf and SWIFT (comparisons.drag.cross_code),
    drawn with this report's runs, and the Mach-1/3 remora count against each knob of its
    criterion (comparisons.drag.remora_sensitivity); none when no peer record is stored."""
    drawn = [(cross_code.figure(summaries, scene.Params, out_dir),
              "R_eff/h_ij against Mach (x1 models): the paper's Table 1 and eq. 4, spf and "
              "SWIFT minimal and SPHENIX, each point the mean of its realisations"),
             (remora_sensitivity.figure(remora_sensitivity.sweeps(), scene.Params, out_dir),
              "Remoras at Mach 1/3 against each knob of their criterion, the others at spf's "
              "defaults (grey vertical line), with the paper's "
              f"{paper.REMORAS_MACH_THIRD.value} and the tier's factor-{REMORA_COUNT_FACTOR:g} "
              "band")]
    return [(path, caption) for path, caption in drawn if path is not None]
