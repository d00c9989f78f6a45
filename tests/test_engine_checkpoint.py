"""Simulation.checkpoint / from_checkpoint: a restored run takes bit-identical steps."""

import numpy as np
import pytest

import polylub


@pytest.mark.parametrize("kw", [
    dict(friction=1.0),
    dict(friction=0.5, integrator="predictor_corrector", rolling=0.1),
    dict(control="stress", stress=20.0, friction=1.0, critical_load=0.5, repulsion=0.2),
    dict(friction=0.0, regularization="shift", einstein=False, dashpot=1.0),
    dict(friction=1.0, kn=1e8, max_passes=4),  # stiff, few passes: the set's step factor is below 1
    # stiff, under stress control and the predictor–corrector: predictors whose set froze, solved again at a
    # shorter step, before the checkpoint and after it
    dict(control="stress", stress=20.0, friction=1.0, kn=1e8, integrator="predictor_corrector"),
    # LF_DEM's stiffness law, adjusting kn, kt and the dashpot every 0.01 strain (its state is carried)
    dict(friction=1.0, contact_scheme="explicit", stiffness_law="lfdem", kn=2e4, overlap=0.002,
         tangential_target=0.001, stiffness_interval=0.01, stiffness_start=0.01, dashpot=20.0, kn_min=1e3),
])
def test_restore_is_bitwise(kw):
    s = polylub.Suspension.random(120, 0.52, seed=3)
    a = polylub.Simulation(s, **kw)
    a.run(0.04)
    ck = a.checkpoint()
    assert ck["history_i"].size > 0  # contacts with histories are carried
    if "max_passes" in kw:
        assert ck["run_state"][-1] < 1.0  # the contact set's step factor is carried
    if "stiffness_law" in kw:
        assert ck["run_state"][1] != kw["kn"] and ck["run_state"][4] == ck["run_state"][1]  # kn moved, in force
    a.run(0.06)
    b = polylub.Simulation.from_checkpoint(ck)
    assert b.step == int(ck["step"]) and b.strain == ck["strain"] and b.time == ck["time"]
    b.run(0.06)
    if kw.get("integrator") == "predictor_corrector" and "kn" in kw:
        assert b._engine.predictor_repeats() > 0  # the restored run repeated frozen predictors too
    sa, sb = a.state(), b.state()
    assert a.step == b.step
    for k in ("positions", "velocities", "omega", "angles"):
        assert np.array_equal(sa[k], sb[k]), k
    ha, hb = a.stress_history(), b.stress_history()
    m = len(hb) - 1  # b's first record is the checkpoint configuration
    assert np.array_equal(ha.sigma[-m:], hb.sigma[1:])
    assert np.array_equal(ha.contacts[-m:], hb.contacts[1:])


def test_synchronize_then_continue_equals_restore():
    s = polylub.Suspension.random(100, 0.50, seed=5)
    a = polylub.Simulation(s, friction=1.0)
    a.run(0.03)
    ck = a.checkpoint()
    a.synchronize()  # a second synchronisation changes nothing
    a.run(0.02)
    b = polylub.Simulation.from_checkpoint(ck).run(0.02)
    assert np.array_equal(a.state()["positions"], b.state()["positions"])


def test_bad_checkpoints():
    s = polylub.Suspension.random(60, 0.40, seed=1)
    ck = polylub.Simulation(s).checkpoint()
    with pytest.raises(ValueError, match="checkpoint: format 7"):
        polylub.Simulation.from_checkpoint(dict(ck, checkpoint_format=7))
    with pytest.raises(ValueError, match="checkpoint: not a polylub checkpoint"):
        polylub.Simulation.from_checkpoint({"positions": ck["positions"]})
    bad = dict(ck, history_i=np.array([0.0]), history_j=np.array([1e6]), history_data=np.zeros((1, 10)))
    with pytest.raises(ValueError, match="histories"):
        polylub.Simulation.from_checkpoint(bad)
