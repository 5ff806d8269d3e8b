"""Teacher–student training (train.distill): DAgger with the planner as the teacher."""

from __future__ import annotations

import numpy as np

from train import distill
from waveglider.vector import WaveGliderVectorEnv

ENV = "WaveGliderWings-v2"


def test_a_dagger_round_moves_the_student_toward_the_teachers_actions():
    x, y, teacher_return = distill.collect(ENV, None, 2, distill.DISTILL_SEED, 2, False)
    assert x.shape == (2 * 240, WaveGliderVectorEnv(1, env_id=ENV, motion_history=2)._batch.obs_dim)
    assert y.shape == (2 * 240, 2) and np.all(np.abs(y) <= 1.0)
    student, loss = distill.fit(x, y, epochs=30, seed=0)
    # Closer to the teacher than the best constant action (the labels' mean).
    baseline = float(((y - y.mean(axis=0)) ** 2).mean())
    assert loss < 0.5 * baseline, (loss, baseline)
    predicted = student.policy()(x)
    assert float(((predicted - y) ** 2).mean()) < 0.5 * baseline
    # A student round: the student acts, the teacher labels the states it visits.
    x2, y2, student_return = distill.collect(ENV, student, 2, distill.DISTILL_SEED + 2, 2, False)
    assert x2.shape == x.shape and np.isfinite(student_return) and np.isfinite(teacher_return)
    # … its labels are the teacher's (grid actions), not what the student played.
    from train.planner import plans

    grid = {tuple(a) for a in plans(ENV)["grid"].tolist()}
    assert {tuple(a) for a in y.tolist()} <= grid
    assert {tuple(a) for a in y2.tolist()} <= grid
    assert not np.array_equal(student.policy()(x2), y2)


def test_the_sensed_student_has_no_input_for_the_privileged_channel():
    x, y, _ = distill.collect(ENV, None, 1, distill.DISTILL_SEED, 1, False)
    student, _ = distill.fit(x, y, epochs=1, seed=0)
    sensed = WaveGliderVectorEnv(1, env_id=ENV, motion_history=1)._batch
    assert student.layers[0][0].shape[1] == sensed.obs_dim
    xp, yp, _ = distill.collect(ENV, None, 1, distill.DISTILL_SEED, 1, True)
    privileged, _ = distill.fit(xp, yp, epochs=1, seed=0)
    assert privileged.layers[0][0].shape[1] > sensed.obs_dim
    # Same states, same teacher: the privileged run only appends the channel.
    np.testing.assert_array_equal(xp[:, : sensed.obs_dim], x)
    np.testing.assert_array_equal(yp, y)


def test_a_saved_student_is_a_run_the_loader_plays(tmp_path):
    import json

    import pytest

    from train import harness
    from waveglider.errors import InvalidInputError
    from waveglider.policy import load_policy, read_run

    x, y, _ = distill.collect(ENV, None, 1, distill.DISTILL_SEED, 1, False)
    student, _ = distill.fit(x, y, epochs=2, seed=0)
    record = {"env_id": ENV, "env_kwargs": {"motion_history": 1}, "privileged": False}
    run = distill.save_run(tmp_path / "dagger_wings_v2_h1", student, record)
    info = read_run(run)
    assert (info.algorithm, info.env_id, info.env_kwargs) == ("dagger", ENV, {"motion_history": 1})
    played = harness.run(load_policy(run), ENV, 2, max_episode_steps=5, motion_history=1)
    direct = harness.run(student.policy(), ENV, 2, max_episode_steps=5, motion_history=1)
    assert [e.reward for e in played] == [e.reward for e in direct]
    with pytest.raises(InvalidInputError, match="distilled student with no torch model"):
        load_policy(run, network="torch")
    (run / "student.json").write_text(json.dumps({**record, "privileged": True}))
    with pytest.raises(InvalidInputError, match="a privileged student reads"):
        read_run(run)


def test_a_student_with_the_wave_probe_sees_it_and_is_no_row_of_the_summary(tmp_path):
    import json

    from train import evaluate
    from waveglider.policy import read_run

    x, y, _ = distill.collect(ENV, None, 1, distill.DISTILL_SEED, 1, False, probe=8.0)
    plain, _, _ = distill.collect(ENV, None, 1, distill.DISTILL_SEED, 1, False)
    # The same states and labels; the probe's two readings come before the history's.
    n = WaveGliderVectorEnv(1, env_id=ENV)._batch.obs_dim
    assert x.shape[1] == plain.shape[1] + 2
    np.testing.assert_array_equal(x[:, :n], plain[:, :n])
    np.testing.assert_array_equal(x[:, n + 2 :], plain[:, n:])
    assert distill.sensors(1, 8.0) == {"motion_history": 1, "wave_probe_m": 8.0}
    assert distill.sensors(4) == {"motion_history": 4}
    student, _ = distill.fit(x, y, epochs=1, seed=0)
    record = {
        "env_id": ENV,
        "env_kwargs": distill.sensors(1, 8.0),
        "privileged": False,
        "sensor": "wave_probe_m=8",
    }
    run = distill.save_run(tmp_path / "dagger_wings_v2_h1_probe8", student, record)
    assert read_run(run).env_kwargs == {"motion_history": 1, "wave_probe_m": 8.0}
    assert evaluate.learned_runs(tmp_path) == {}
    (run / "student.json").write_text(json.dumps({**record, "sensor": None}))
    assert evaluate.learned_runs(tmp_path) == {run.name: ENV}


def test_a_residual_student_learns_the_teacher_minus_the_law_and_plays_on_top_of_it(tmp_path):

    from waveglider.policy import load_policy, read_run

    env_id = "WaveGlider-v2"
    law, gains = distill.residual_base(env_id)
    x, y, _ = distill.collect(env_id, None, 1, distill.DISTILL_SEED, 1, False, base=law)
    # The labels are the teacher's actions less the law's, on the same states.
    x0, y0, _ = distill.collect(env_id, None, 1, distill.DISTILL_SEED, 1, False)
    np.testing.assert_array_equal(x, x0)
    np.testing.assert_allclose(y, np.clip(y0 - law(x0), -1, 1), atol=1e-6)
    # The thrust is the law's (the teacher takes it from the law): no correction to learn.
    assert np.all(y[:, 2] == 0.0)
    student, _ = distill.fit(x, y, epochs=2, seed=0)
    record = {
        "env_id": env_id,
        "env_kwargs": {"motion_history": 1},
        "residual": 1.0,
        "residual_base_gains": gains,
    }
    run = distill.save_run(tmp_path / "dagger_v2_h1_residual", student, record)
    assert read_run(run).residual == 1.0
    played = load_policy(run)(x[:50])
    expected = np.clip(law(x[:50]) + student.policy()(x[:50]), -1, 1)
    np.testing.assert_array_equal(played, expected.astype(np.float32))
    np.testing.assert_array_equal(distill.student_policy(student, law)(x[:50]), played)
