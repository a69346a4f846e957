"""The peer rule (docs/design.md): a bound on an error from a peer code on the same particles.

The bound is SWIFT minimal's value moved away from it by the spread between SWIFT's two schemes,
|SPHENIX - minimal|: up for a quantity where lower is better (an L1 norm), down where higher is
better (a peak density). The two correct schemes then both satisfy the rule by construction (the
bound is never tighter than the other scheme's own value, which rounding alone could make it),
and the allowance is never set from spf's own result.
"""


def peer_bound(minimal, other, lower_is_better, spread=None):
    """(bound, relative spread s): minimal (1 + s) for lower-is-better, minimal (1 - s) else,
    with s = |other/minimal - 1|; a given ``spread`` (from another resolution) replaces s and
    ``other`` is then not used."""
    if spread is None:
        spread = abs(other / minimal - 1.0)
        if lower_is_better:
            return max(minimal * (1.0 + spread), other), spread
        return min(minimal * (1.0 - spread), other), spread
    return (minimal * (1.0 + spread) if lower_is_better else minimal * (1.0 - spread)), spread
