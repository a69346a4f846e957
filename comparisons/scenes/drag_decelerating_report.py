"""Report hooks of ``drag_decelerating`` kept out of its code hash (harness/contract.py: a
scene's report companion). The scene module holds the hooks that were there when its stored
runs were made; a hook added here re-judges and redraws those runs without re-running them.
"""

from ..drag import cross_code, remora_sensitivity
from . import drag_decelerating as scene


def tier_figure(summaries, out_dir):
    """The tier's figures from the stored peer records (reference/peers/drag): R_eff/h_ij
    against Mach for the paper, spf and SWIFT (comparisons.drag.cross_code), drawn with this
    report's runs, and the Mach-1/3 remora count against each knob of its criterion
    (comparisons.drag.remora_sensitivity); none when no SWIFT run is stored."""
    drawn = [(cross_code.figure(summaries, scene.Params, out_dir),
              "R_eff/h_ij against Mach (x1 models): the paper's Table 1 and eq. 4, spf and "
              "SWIFT minimal and SPHENIX, each point the mean of its realisations"),
             (remora_sensitivity.figure(remora_sensitivity.sweeps(), scene.Params, out_dir),
              "Remoras at Mach 1/3 against each knob of their criterion, the others at spf's "
              "defaults (dotted), with the paper's 44 and the tier's factor-2 band")]
    return [(path, caption) for path, caption in drawn if path is not None]
