"""``waveglider replay`` plays a saved run as the evaluation harness does: the one loader
(``waveglider.replay.load_policy``) applies the run's frame stack and residual controller,
the replay's metric of a held-out episode is the harness's, the env id comes from run.json
(a contradicting ``--env`` is a named error) and frames stream to the writer."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

pytest.importorskip("stable_baselines3")

import waveglider
from train import harness
from waveglider import replay
from waveglider.cli import main

RESULTS = Path(__file__).parents[1] / "train" / "results"


@pytest.fixture(autouse=True)
def one_torch_thread():
    # As the evaluation runs (train.evaluate): the actions do not depend on how torch splits
    # a product between threads.
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def copy_run(name: str, tmp_path: Path, **changes) -> Path:
    """A copy of a committed run whose run.json has ``changes``."""
    target = tmp_path / name
    shutil.copytree(RESULTS / name, target)
    run = json.loads((target / "run.json").read_text())
    run.update(changes)
    (target / "run.json").write_text(json.dumps(run))
    return target


def test_the_harness_replay_and_rllib_share_one_loader():
    assert harness.load_policy is replay.load_policy
    info = replay.read_run(RESULTS / "ppo_wings_v1_residual")
    assert (info.env_id, info.frame_stack, info.residual) == ("WaveGliderWings-v1", 1, 0.3)
    assert info.residual_base_gains is not None
    info = replay.read_run(RESULTS / "ppo_wings_v1_stack4")
    assert (info.env_id, info.frame_stack, info.residual) == ("WaveGliderWings-v1", 4, 0.0)


@pytest.mark.parametrize("run_name", ["ppo_wings_v1_residual", "ppo_wings_v1_stack4"])
def test_replay_plays_the_policy_the_harness_evaluated(run_name):
    # The first held-out episode (seed 900 000) in full: the replay's metric is the harness's
    # for the same episode, bitwise. (The committed summary played it in a batch of 32, and
    # torch's products round differently for a batch of 1, so its numbers are reproduced by
    # the harness in batches as it ran them: test_guidance's and test_train's reproduction
    # tests.)
    run_dir = RESULTS / run_name
    env_id = replay.read_run(run_dir).env_id
    seed = harness.held_out(env_id).seed
    (episode,) = harness.run(harness.load_policy(run_dir), env_id, 1, seed=seed)
    result = replay.rollout(policy=run_dir, seed=seed, frames=False)
    assert result["env_id"] == env_id
    assert result["metric_name"] == waveglider.spec(env_id)["metric"]
    assert result["steps"] == 240
    assert result["progress_m"] == episode.progress_m
    assert result["metric"] == episode.metric
    assert result["reward"] == pytest.approx(episode.reward, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(
    ("run_name", "without"),
    [("ppo_wings_v1_residual", {"residual": 0.0}), ("ppo_wings_v1_stack4", {"frame_stack": 1})],
)
def test_a_replay_that_ignored_run_json_would_play_another_policy(run_name, without, tmp_path):
    # What the replay did before: the same model without the run's residual controller or
    # frame stack plays different actions from the first steps on.
    steps = 12
    seed = harness.held_out("WaveGliderWings-v1").seed
    faithful = replay.rollout(policy=RESULTS / run_name, seed=seed, steps=steps, frames=False)
    if "frame_stack" in without:
        # The stacked model cannot even take a single frame.
        with pytest.raises(ValueError):
            replay.rollout(policy=copy_run(run_name, tmp_path, **without), seed=seed, steps=1)
        return
    ignored = replay.rollout(
        policy=copy_run(run_name, tmp_path, **without), seed=seed, steps=steps, frames=False
    )
    assert ignored["progress_m"] != faithful["progress_m"]


def test_the_replay_plays_the_runs_env_kwargs(tmp_path):
    run_dir = copy_run("ppo_wings_v1_stack4", tmp_path, env_kwargs={"max_episode_steps": 5})
    result = replay.rollout(policy=run_dir, seed=3, frames=False)
    assert result["steps"] == 5
    (episode,) = harness.run(
        harness.load_policy(run_dir), "WaveGliderWings-v1", 1, seed=3, max_episode_steps=5
    )
    assert result["metric"] == episode.metric


def test_an_env_that_is_not_the_runs_is_a_named_error(capsys):
    run_dir = RESULTS / "ppo_wings_v1_residual"
    with pytest.raises(replay.EnvMismatchError) as caught:
        replay.rollout("WaveGlider-v1", run_dir, steps=1, frames=False)
    err = caught.value
    assert isinstance(err, ValueError) and isinstance(err, waveglider.InvalidInputError)
    assert (err.argument, err.expected, err.received) == (
        "env_id",
        "WaveGliderWings-v1",
        "WaveGlider-v1",
    )
    code = main(["replay", "--env", "WaveGlider-v1", "--policy", str(run_dir), "--no-video"])
    assert code == 2
    message = capsys.readouterr().err
    assert "--env" in message and "'WaveGlider-v1'" in message
    assert "'WaveGliderWings-v1'" in message and "Traceback" not in message


def test_frames_stream_to_the_writer_one_at_a_time():
    seen = []
    result = replay.rollout("WaveGliderWings-v1", seed=1, steps=2, on_frame=seen.append)
    assert result["frames"] == []
    assert len(seen) == 3 and seen[0].shape == (480, 640, 3)
    kept = replay.rollout("WaveGliderWings-v1", seed=1, steps=2)
    assert len(kept["frames"]) == 3


def test_cli_replays_a_stacked_run_on_its_own_env(tmp_path, capsys):
    pytest.importorskip("imageio")
    out = tmp_path / "stack4.gif"
    run_dir = RESULTS / "ppo_wings_v1_stack4"
    assert main(["replay", "--policy", str(run_dir), "--steps", "2", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert f"wrote {out} (3 frames)" in printed
    assert out.stat().st_size > 0
    assert replay.map_path(out).stat().st_size > 0
    assert "mean speed made good (m/s)" in printed


def test_a_residual_run_replays_outside_the_checkout_as_inside(tmp_path):
    # The console script has no checkout on its path: the loader takes the residual run's
    # controller from the checkout that holds the run, and plays the same actions.
    import os
    import subprocess
    import sys

    run_dir = RESULTS / "ppo_wings_v1_residual"
    code = (
        "import importlib.util, torch\n"
        "assert importlib.util.find_spec('train') is None\n"
        "torch.set_num_threads(1)\n"
        "from waveglider.replay import rollout\n"
        f"r = rollout(policy={str(run_dir)!r}, seed=900000, steps=6, frames=False)\n"
        "print(repr(r['progress_m']))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    inside = replay.rollout(policy=run_dir, seed=900_000, steps=6, frames=False)
    assert float(out.stdout.strip()) == inside["progress_m"]


def test_the_package_never_imports_train():
    # The package works installed from a wheel: no module of it imports the checkout's train/.
    import ast

    package = Path(waveglider.__file__).parent
    for path in sorted(package.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            assert not [n for n in names if n.split(".")[0] == "train"], path.name


def test_a_residual_run_copied_out_of_the_checkout_replays_the_same(tmp_path):
    # Nothing of the checkout is needed: the run's own run.json names its controller's gains.
    import os
    import subprocess
    import sys

    run_dir = copy_run("ppo_wings_v1_residual", tmp_path)
    code = (
        "import importlib.util, torch\n"
        "assert importlib.util.find_spec('train') is None\n"
        "torch.set_num_threads(1)\n"
        "from waveglider.replay import rollout\n"
        f"r = rollout(policy={str(run_dir)!r}, seed=900000, steps=6, frames=False)\n"
        "print(repr(r['progress_m']))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    inside = replay.rollout(
        policy=RESULTS / "ppo_wings_v1_residual", seed=900_000, steps=6, frames=False
    )
    assert float(out.stdout.strip()) == inside["progress_m"]
