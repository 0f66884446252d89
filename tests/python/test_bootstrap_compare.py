"""tools/ident/flight/bootstrap_compare.py: half-yo units, and the bootstrap interval of the RMS
difference on synthetic errors where the answer is known."""
import importlib.util
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("bootstrap_compare", ROOT / "tools/ident/flight/bootstrap_compare.py")
bc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bc)


def yo_log(n_yos=8, per=50):
    pitch = np.concatenate([np.full(per, -0.4 if k % 2 == 0 else 0.4) for k in range(2 * n_yos)])
    t = np.arange(pitch.size, dtype=float)
    return t, pitch


def test_half_yos_are_runs_of_one_pitch_sign():
    t, pitch = yo_log(3, 10)
    mask = np.ones(t.size, bool)
    mask[5] = False
    lab = bc.half_yos(mask, pitch, t)
    assert lab[5] == -1
    assert lab.max() == 5
    for k in range(6):
        s = np.sign(pitch[lab == k])
        assert np.all(s == s[0])
    # A gap longer than max_gap_s starts a new unit even with the same sign.
    t2 = t.copy()
    t2[3:] += 100.0
    assert bc.half_yos(mask, pitch, t2, max_gap_s=30.0).max() == 6


def test_interval_excludes_zero_when_one_model_is_better_on_every_unit():
    rng = np.random.default_rng(3)
    t, pitch = yo_log(8, 50)
    mask = np.ones(t.size, bool)
    lab = bc.half_yos(mask, pitch, t)
    units = [np.unique(lab[pitch < 0]), np.unique(lab[pitch >= 0])]
    e_b = rng.normal(0.0, 0.02, t.size)
    e_a = 0.9 * e_b  # 10 % smaller everywhere
    r = bc.compare(e_a, e_b, lab, units, np.random.default_rng(1), 2000)
    assert np.isclose(r["d"], r["a"] - r["b"])
    assert np.isclose(r["a"], 0.9 * r["b"])
    assert r["hi"] < 0.0 and r["lo"] < r["d"] < r["hi"]


def test_interval_covers_zero_for_two_noisy_models_of_equal_skill():
    rng = np.random.default_rng(5)
    t, pitch = yo_log(8, 50)
    lab = bc.half_yos(np.ones(t.size, bool), pitch, t)
    units = [np.unique(lab[pitch < 0]), np.unique(lab[pitch >= 0])]
    e_a = rng.normal(0.0, 0.02, t.size)
    e_b = rng.normal(0.0, 0.02, t.size)
    r = bc.compare(e_a, e_b, lab, units, np.random.default_rng(2), 2000)
    assert r["lo"] < 0.0 < r["hi"]


def test_spike_rule_flags_a_jump_from_the_running_median_and_not_a_steady_ramp():
    t = np.arange(200, dtype=float)
    U = 0.35 - 0.0005 * t  # a glide slowing with depth: 0.1 m/s over 200 s, never a spike
    U[120:123] = [0.45, 0.55, 0.45]  # a DVL spike: 0.2 m/s in 1 s
    U[50] = np.nan  # no sample
    flagged = bc.spikes(t, U, 20.0, 0.05)
    assert set(np.flatnonzero(flagged)) == {120, 121, 122}
    # The rule is "further than max_dev from the median of +-window" (the spike top is 0.26 from it).
    assert not bc.spikes(t, U, 20.0, 0.3).any()
