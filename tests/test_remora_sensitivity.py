"""The remora count against its criterion (comparisons.drag.remora_sensitivity): at spf's
default it gives the run's own in-run count, with residence 1 it is remoras.count_remoras,
subsampling keeps the record consistent, and on a made-up record it counts exactly the
particles built to co-move (a known answer) and none of those built to stay behind (a control).
"""

import json

import numpy as np
import pytest

from comparisons.drag import remora_sensitivity as sensitivity
from comparisons.drag import remoras
from comparisons.drag.run_checks import arithmetic_h_ij
from comparisons.harness.score_drag_reduced import read_reduced
from comparisons.scenes import drag_decelerating

SPF_RUN = sensitivity.PEER_FOLDER / "spf" / f"{sensitivity.MODEL}.hdf5"


@pytest.fixture(scope="module")
def stored():
    return read_reduced(SPF_RUN)


def test_the_default_criterion_gives_the_run_s_in_run_count(stored):
    p, _, _, measured = stored
    in_run = json.loads(SPF_RUN.with_suffix(".in_run.json").read_text())["rows"]
    count = sensitivity.criterion_count(measured["neighbourhood"], p, measured["h_clump"],
                                        measured["h_hot"])
    assert count == in_run["remoras"]


@pytest.mark.parametrize("radius", [2.0, 3.0])
def test_residence_one_is_the_tier_s_count(stored, radius):
    p, _, _, measured = stored
    record = measured["neighbourhood"]
    residence = radius * arithmetic_h_ij(measured["h_clump"], measured["h_hot"])
    window = remoras.remora_window(record, p.box_mpc, 2 * residence, 0.1 * p.t_end)
    tier = remoras.count_remoras(record, p.box_mpc, residence, window, 0.5)
    assert sensitivity.count(record, p.box_mpc, residence, window, 0.5) == len(tier.ids)


def test_no_count_past_the_kept_radius_or_in_a_window_the_run_would_refuse(stored):
    p, _, _, measured = stored
    h = (measured["h_clump"], measured["h_hot"])
    record = measured["neighbourhood"]
    kept = sensitivity.kept_radius_mpc(SPF_RUN)
    assert np.isnan(sensitivity.criterion_count(record, p, *h, radius=3.2, kept_mpc=kept))
    assert np.isfinite(sensitivity.criterion_count(record, p, *h, radius=3.0, kept_mpc=kept))
    # every 10th sample leaves fewer than the run's MIN_WINDOW_SAMPLES in the window
    assert np.isnan(sensitivity.criterion_count(record, p, *h, cadence=10))
    assert sensitivity.criterion_count(record, p, *h, cadence=2) == pytest.approx(
        sensitivity.count(sensitivity.subsampled(record, 2), p.box_mpc, 3.0 * arithmetic_h_ij(*h),
                          remoras.remora_window(sensitivity.subsampled(record, 2), p.box_mpc,
                                                6.0 * arithmetic_h_ij(*h), 0.1 * p.t_end), 0.5))


def test_looser_knobs_never_count_fewer(stored):
    p, _, _, measured = stored
    h = (measured["h_clump"], measured["h_hot"])
    record = measured["neighbourhood"]
    by_comoving = [sensitivity.criterion_count(record, p, *h, comoving=c)
                   for c in (0.1, 0.25, 0.5, 1.0)]
    by_residence = [sensitivity.criterion_count(record, p, *h, residence=f)
                    for f in (1.0, 0.75, 0.5)]
    assert by_comoving == sorted(by_comoving) and by_residence == sorted(by_residence)


def test_a_subsampled_record_keeps_the_last_sample_and_its_neighbours(stored):
    record = stored[3]["neighbourhood"]
    assert sensitivity.subsampled(record, 1) is record
    every = sensitivity.subsampled(record, 4)
    assert every["time"][-1] == record["time"][-1] and len(every["time"]) == 25
    last = slice(record["offsets"][-2], record["offsets"][-1])
    np.testing.assert_array_equal(remoras.neighbours(every, 24)[0], record["ids"][last])
    assert every["offsets"][-1] == len(every["ids"]) == len(every["position"])


def _made_up_record(speed=1.0, samples=40, riders=7, laggers=4, visitors=3):
    """A clump moving along x at ``speed`` for 10 time units, and hot particles (positions
    relative to the clump) that the window of the last 2 length units of travel sees as:
    ``riders`` at fixed offsets inside radius 1 (remoras); ``laggers`` inside at both ends but
    falling 1.9 behind (not co-moving: 0.93 of the clump's travel); ``visitors`` co-moving but
    outside radius 1 in 3 of the window's 7 inner samples (not resident at every sample)."""
    rng = np.random.default_rng(3)
    time = np.linspace(0.0, 10.0, samples)
    centre = np.stack([speed * time, np.zeros(samples), np.zeros(samples)], axis=1)
    first = int(np.nonzero(speed * (time[-1] - time) >= 2.0)[0][-1]) if speed else 0
    inner = np.arange(first + 1, samples - 1)
    away = set(inner[len(inner) // 3:len(inner) // 3 + 3].tolist())
    ride = rng.uniform(-0.4, 0.4, (riders + visitors, 3))
    ids, positions, offsets = [], [], [0]
    for k, t in enumerate(time):
        fraction = (t - time[first]) / (time[-1] - time[first]) if speed else 0.0
        lag = np.tile([0.95 - 1.9 * fraction, 0.0, 0.0], (laggers, 1))
        visit = ride[riders:] + ([1.2, 0.0, 0.0] if k in away else 0.0)
        x = np.vstack([ride[:riders], lag, visit])
        ids.append(np.arange(len(x)))
        positions.append(x)
        offsets.append(offsets[-1] + len(x))
    n = offsets[-1]
    return {"time": time, "centre": centre, "velocity": np.tile([speed, 0.0, 0.0], (samples, 1)),
            "offsets": np.array(offsets), "ids": np.concatenate(ids),
            "position": np.vstack(positions), "relative_velocity": np.zeros((n, 3))}


def test_a_made_up_record_counts_what_each_knob_admits():
    record = _made_up_record()
    window = remoras.remora_window(record, 1e6, 2.0)
    assert window is not None and window.samples == 9
    assert sensitivity.count(record, 1e6, 1.0, window, 0.5) == 7  # the riders only
    assert sensitivity.count(record, 1e6, 1.0, window, 1.0) == 7 + 4  # and the laggers
    assert sensitivity.count(record, 1e6, 1.0, window, 0.5, residence=0.5) == 7 + 3
    assert len(remoras.count_remoras(record, 1e6, 1.0, window, 0.5).ids) == 7
    # control: gas that only falls behind the clump holds no remora, under either count
    behind = _made_up_record(riders=0, visitors=0)
    assert sensitivity.count(behind, 1e6, 1.0, window, 0.5) == 0
    assert sensitivity.count(behind, 1e6, 1.0, window, 0.5, residence=0.5) == 0


def _results(**counts):
    nan = float("nan")
    base = {knob: [nan] * len(values) for knob, values in sensitivity.AXES.items()}
    return [{"counts": {**base, **counts}, "revision": "abc"}]


def test_the_table_and_sentence_follow_the_counts():
    text = sensitivity.markdown({"spf arithmetic": _results(
        comoving=[0.0, 5.0, 30.0, 40.0, 80.0], radius=[1.0, 2.0, 3.0, 30.0])},
        drag_decelerating.Params)
    assert "| co-motion: displacement / clump's | 0.5 (default) | 30.0 (1) |" in text
    assert "spf arithmetic (1 run): 30.0 at spf's default; 0.0 (co-motion" in text
    assert "to 80.0 (co-motion: displacement / clump's 1)" in text
    # the tier's own test (log10 within log10 2, fixed_rows.remora_count_row) decides "pass"
    assert ("would pass only under residence radius [h_ij] 3, co-motion: displacement / "
            "clump's 0.5, co-motion: displacement / clump's 0.75, co-motion: displacement / "
            "clump's 1") in text
    assert "(runs: spf arithmetic 1)" in text
    assert sensitivity.markdown({}, drag_decelerating.Params) == ""


def test_a_code_without_a_default_window_says_so():
    text = sensitivity.markdown({"SWIFT minimal": _results(window=[60.0, 70.0, *[float("nan")] * 3])},
                                drag_decelerating.Params)
    assert "SWIFT minimal (1 run): no count at spf's default" in text
    assert "would pass only under window travel [residence diameters] 0.25, window" in text


def test_the_tier_factor_is_the_tier_s_rule_at_its_edges():
    assert sensitivity.within_tier_factor(44.0) and sensitivity.within_tier_factor(88.0 - 1e-9)
    assert not sensitivity.within_tier_factor(21.9) and not sensitivity.within_tier_factor(0.0)
