"""The learning environments: Gymnasium's and PettingZoo's own checkers, vector worlds equal
to single ones, episodes that replay through ``run``, bad arguments said clearly."""

from __future__ import annotations

import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
_audio = os.environ.get("SDL_AUDIODRIVER")
pytest.importorskip("pettingzoo")  # which sets SDL_AUDIODRIVER=dsp on import: put back
if _audio is not None:
    os.environ["SDL_AUDIODRIVER"] = _audio

import robotarena.scenarios.envs as envs  # noqa: E402
from robotarena.scenarios import load_scenario, read_run, render_frame, run_scenario  # noqa: E402
from robotarena.scenarios.envs.registry import NAVIGATION  # noqa: E402

FAST = {"dt": 0.01, "duration": 2.0,
        "defaults.control.angular_speed": {"kp": 0.8, "ki": 1.0, "kd": 0.0, "saturation": 4.0}}


def steer(obs: np.ndarray) -> np.ndarray:
    """A proportional policy toward the goal (obs[..., :2] is the goal in the robot frame)."""
    gx, gy = obs[..., 0], obs[..., 1]
    return np.stack([np.clip(gx, -1.0, 1.0), np.clip(3.0 * np.arctan2(gy, gx), -2.0, 2.0)],
                    axis=-1)


def test_gymnasium_check_env_passes_on_arena_env() -> None:
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # advice on unbounded speeds and action scaling
        check_env(envs.ArenaEnv("crossing", overrides=FAST, randomize=True))
        check_env(envs.ArenaEnv("crossing", overrides=FAST, action="wrench"))
        batched = envs.ArenaEnv(NAVIGATION, randomize=True)  # on the batch kernel
        assert type(batched.world).__name__ == "BatchedWorld"
        check_env(batched)


def test_pettingzoo_parallel_api_and_seed_tests_pass(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SDL_AUDIODRIVER", os.environ.get("SDL_AUDIODRIVER", "dummy"))
    from pettingzoo.test import parallel_api_test, parallel_seed_test  # sets it to dsp

    batched = envs.ArenaParallelEnv("crossing", overrides=FAST)  # every robot an agent
    assert type(batched.world).__name__ == "BatchedWorld"
    parallel_api_test(batched, num_cycles=30)
    parallel_api_test(envs.ArenaParallelEnv("crossing", overrides=FAST, batched=False),
                      num_cycles=30)
    parallel_seed_test(lambda: envs.ArenaParallelEnv("crossing", overrides=FAST,
                                                     randomize=True))


def test_registered_ids_make_working_envs() -> None:
    env = gymnasium.make("robotarena/Navigation-v0")
    obs, info = env.reset(seed=0)
    assert obs.shape == (4,) and info["distance"] >= 0.5
    env2 = gymnasium.make("robotarena/Crossing-v0")
    obs2, _ = env2.reset(seed=0)
    assert obs2.shape == (4 + 5 * 3,)  # goal, v, w and the three other robots


def lockstep(vec: object, singles: list[object], seed: int, steps: int,
             policy: object = None) -> tuple[float, float, float, int]:
    """Step the vector env and its single envs (ArenaParallelEnv, seeded seed + m) on the
    same actions (random uniform in [-1, 1], or ``policy(obs)``) through autoresets; the
    largest differences of poses (m), rewards and observations, and the resets seen."""
    obs, _ = vec.reset(seed=seed)  # type: ignore[attr-defined]
    n = vec.n_agents  # type: ignore[attr-defined]
    worst = [0.0, 0.0, 0.0]

    def note(k: int, value: float) -> None:
        worst[k] = max(worst[k], float(value))

    for m, single in enumerate(singles):
        first, _ = single.reset(seed=seed + m)  # type: ignore[attr-defined]
        note(2, np.abs(np.stack(list(first.values())) - obs.reshape(len(singles), n, -1)[m]
                       ).max())
    rng = np.random.default_rng(3)
    resets = 0
    for _ in range(steps):
        shaped = obs.reshape(len(singles), n, -1)
        act = rng.uniform(-1.0, 1.0, (len(singles), n, 2)) if policy is None else (
            policy(shaped))  # type: ignore[operator]
        obs, rewards, _, _, info = vec.step(act if n > 1 else act[:, 0])  # type: ignore[attr-defined]
        got_obs = obs.reshape(len(singles), n, -1)
        got_r = rewards.reshape(len(singles), n)
        got_pose = info["pose"].reshape(len(singles), n, 3)
        for m, single in enumerate(singles):
            names = single.possible_agents  # type: ignore[attr-defined]
            if not single.agents:  # type: ignore[attr-defined]
                again, _ = single.reset()  # type: ignore[attr-defined]
                resets += 1
                note(2, np.abs(np.stack([again[a] for a in names]) - got_obs[m]).max())
                continue
            live = list(single.agents)  # type: ignore[attr-defined]
            o, r, _, _, inf = single.step(  # type: ignore[attr-defined]
                {a: act[m, k] for k, a in enumerate(names) if a in live})
            for k, a in enumerate(names):
                if a in o:
                    note(0, np.abs(inf[a]["pose"] - got_pose[m, k]).max())
                    note(1, abs(r[a] - got_r[m, k]))
                    note(2, np.abs(o[a] - got_obs[m, k]).max())
    return worst[0], worst[1], worst[2], resets


@pytest.mark.parametrize("batched", [False, True])
def test_vector_worlds_equal_single_envs_bit_for_bit(batched: bool) -> None:
    """World m of the vector env steps exactly as ArenaParallelEnv seeded with seed + m,
    through autoresets, on random actions with contacts: byte-identical with one
    Simulation per world; on the batch kernel, byte-identical with one world (tile 0
    lies at the origin, as the single env's arena)."""
    m_envs = 1 if batched else 3
    kw = {"overrides": FAST, "randomize": True}
    vec = envs.ArenaVectorEnv("crossing", m_envs, batched=batched, **kw)
    assert vec.batched is batched
    singles = [envs.ArenaParallelEnv("crossing", batched=False, **kw) for _ in range(m_envs)]
    assert lockstep(vec, singles, 11, 45) == (0.0, 0.0, 0.0, 2 * m_envs)


@pytest.mark.parametrize(("scenario", "overrides"), [(NAVIGATION, {}), ("crossing", FAST)])
def test_batched_worlds_equal_single_envs_within_1e9_m(scenario: object,
                                                       overrides: dict[str, object]) -> None:
    """Worlds side by side in one engine space: each within 1e-9 m of its single env
    (their coordinates carry the tile's offset, which rounds differently) under a
    goal-seeking policy, through autoresets, where no robot is pressed by two things at
    once (in piles the engine's contact order differs: docs/LEARNING.md); observations
    within float32 rounding."""
    kw = {"overrides": overrides, "randomize": True}
    vec = envs.ArenaVectorEnv(scenario, 5, **kw)  # type: ignore[arg-type]
    assert vec.batched and vec.num_envs == 5
    singles = [envs.ArenaParallelEnv(scenario, batched=False, **kw)  # type: ignore[arg-type]
               for _ in range(5)]
    pose, reward, obs, resets = lockstep(vec, singles, 7, 60, steer)
    assert resets >= 5
    assert pose <= 1e-9 and reward <= 1e-9 and obs <= 1e-5
    assert pose > 0.0  # the offsets do round: the batch is not the Simulation in disguise


def test_the_batch_kernel_is_the_simulation_for_one_world() -> None:
    """ArenaEnv on the batch kernel (the default where it can) and on a Simulation: the
    same observations, rewards, flags and info, bit for bit, wrench actions too."""
    for action in ("speed", "wrench"):
        fast = envs.ArenaEnv(NAVIGATION, randomize=True, action=action)
        slow = envs.ArenaEnv(NAVIGATION, randomize=True, action=action, batched=False)
        assert type(fast.world).__name__ == "BatchedWorld"
        assert type(slow.world).__name__ == "World"
        rng = np.random.default_rng(5)
        for seed in range(3):
            a, info_a = fast.reset(seed=seed)
            b, info_b = slow.reset(seed=seed)
            assert np.array_equal(a, b) and info_a.keys() == info_b.keys()
            done = False
            while not done:
                act = rng.uniform(fast.action_space.low, fast.action_space.high)
                a, ra, ta, ua, info_a = fast.step(act)
                b, rb, tb, ub, info_b = slow.step(act)
                assert np.array_equal(a, b) and (ra, ta, ua) == (rb, tb, ub)
                for key in info_a:
                    assert np.array_equal(info_a[key], info_b[key]), key
                done = ta or ua


def test_batched_is_refused_with_the_reason() -> None:
    with pytest.raises(ValueError, match="batched=True.*'north'.*run their own controllers"):
        envs.ArenaEnv("crossing", batched=True)
    with pytest.raises(ValueError, match="batched=True.*lidar"):
        envs.ArenaParallelEnv("warehouse_lidar", batched=True, overrides={"dt": 0.01})
    with pytest.raises(ValueError, match="batched=True.*record_to"):
        envs.ArenaVectorEnv(NAVIGATION, 2, batched=True, record_to="never-made")
    with pytest.raises(ValueError, match="batched must be True, False or None"):
        envs.ArenaEnv(NAVIGATION, batched="yes")
    assert not Path("never-made").exists()
    assert not envs.ArenaVectorEnv("crossing", 2, agents=["west"]).batched


def test_recorded_episode_replays_through_run_identically(tmp_path: Path) -> None:
    env = envs.ArenaEnv("crossing", overrides=FAST, randomize=True, record_to=tmp_path / "rec")
    env.reset(seed=4)
    env.action_space.seed(4)
    done = False
    while not done:
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        done = term or trunc
    episode = env.last_recording
    assert episode is not None and (episode / "summary.json").is_file()
    replay = run_scenario(load_scenario(episode / "scenario.yaml"), tmp_path / "replay")
    a, b = read_run(episode).trajectory(), read_run(replay.run_dir).trajectory()
    rows = a["t"].shape[0]
    for column in a:
        assert np.array_equal(a[column], b[column][:rows]), column
    frame = render_frame(episode)  # render and report read it like any run
    assert frame.ndim == 3 and frame.shape[2] == 3


def test_the_run_command_replays_a_recorded_episode(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    from cli_support import run_cli

    env = envs.ArenaEnv(NAVIGATION, randomize=True, record_to=tmp_path / "rec")
    obs, _ = env.reset(seed=2)
    done = False
    while not done:
        obs, _, term, trunc, _ = env.step(steer(obs))
        done = term or trunc
    episode = tmp_path / "rec" / "episode_000000"
    code, _, err = run_cli(["run", str(episode / "scenario.yaml"), "--out",
                            str(tmp_path / "again"), "--no-progress"], monkeypatch, capsys)
    assert code == 0, err
    a, b = read_run(episode), read_run(tmp_path / "again")
    first, second = a.summary["robots"]["robot"], b.summary["robots"]["robot"]
    assert first["status"] == second["status"] == "completed"
    assert first["completion_time"] == second["completion_time"] > 0
    # the run stops at the step its robot completes, the episode at the end of that action:
    # every row before those two last ones is the same
    ta, tb = a.trajectory(), b.trajectory()
    rows = ta["t"].shape[0] - 1
    assert rows > 10 and tb["t"][-1] <= ta["t"][-1]
    assert all(np.array_equal(v[:rows], tb[k][:rows]) for k, v in ta.items())


def test_an_episode_of_agents_among_controlled_robots_replays(tmp_path: Path) -> None:
    """Two agents of warehouse_lidar (whose defaults give every robot a controller with
    params), the four others on their lidar controller: the replay is bitwise the episode."""
    env = envs.ArenaParallelEnv("warehouse_lidar", agents=[0, 3],
                                overrides={"dt": 0.01, "duration": 1.5},
                                record_to=tmp_path / "rec")
    env.reset(seed=3)
    rng = np.random.default_rng(0)
    while env.agents:
        env.step({a: rng.uniform(-0.5, 0.5, 2) for a in env.agents})
    episode = tmp_path / "rec" / "episode_000000"
    replay = run_scenario(load_scenario(episode / "scenario.yaml"), tmp_path / "replay")
    a, b = read_run(episode).trajectory(), read_run(replay.run_dir).trajectory()
    rows = a["t"].shape[0]
    assert rows > 10 and all(np.array_equal(a[c], b[c][:rows]) for c in a)


def test_navigation_reaches_goal_terminates_with_bonus() -> None:
    env = envs.ArenaEnv(NAVIGATION, randomize=True)
    obs, info = env.reset(seed=1)
    total, term, trunc = 0.0, False, False
    while not (term or trunc):
        obs, reward, term, trunc, info = env.step(steer(obs))
        total += reward
    assert term and not trunc and info["is_success"]
    assert reward > 0.9  # the success bonus of 1 on the last step
    assert info["distance"] < 0.2


def test_randomized_starts_and_goals_are_free_and_seeded() -> None:
    env = envs.ArenaParallelEnv("warehouse_lidar", agents=[0, 1, 2],
                                overrides={"dt": 0.01}, randomize=True)
    from robotarena.scenarios.envs.sampling import obstacle_clearance

    for seed in range(5):
        _, infos = env.reset(seed=seed)
        poses = np.array([infos[a]["pose"][:2] for a in env.possible_agents])
        goals = np.array([infos[a]["goal"] for a in env.possible_agents])
        sim = env.world.sim
        assert sim is not None
        every = np.stack([sim.world.x, sim.world.y], axis=1)
        gaps = np.hypot(*(every[:, None, :] - every[None, :, :]).transpose(2, 0, 1))
        np.fill_diagonal(gaps, np.inf)
        assert gaps.min() >= 0.3 + 0.05  # two radii of 0.15 m and the clearance
        for point in np.vstack([poses, goals]):
            for obstacle in env.prepared.obstacles:
                assert obstacle_clearance(point[:1], point[1:], obstacle)[0] >= 0.2 - 1e-12
        env.reset(seed=seed + 100)
        other = env.world.goals.copy()
        env.reset(seed=seed)
        assert np.array_equal(env.world.goals, goals) and not np.array_equal(other, goals)


def test_render_returns_the_live_frame() -> None:
    env = envs.ArenaEnv(NAVIGATION, randomize=True, render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    first = env.render()
    assert first is not None and first.shape == (400, 400, 3) and first.dtype == np.uint8
    for _ in range(10):
        obs, *_ = env.step(steer(obs))
    assert not np.array_equal(first, env.render())
    assert envs.ArenaEnv(NAVIGATION, randomize=True).render() is None


def test_custom_reward_function_by_name() -> None:
    env = envs.ArenaEnv(NAVIGATION, randomize=True, reward=f"{__name__}:distance_reward")
    env.reset(seed=0)
    _, reward, *_, info = env.step(np.zeros(2))
    assert reward == pytest.approx(-info["distance"])


def distance_reward(inputs: object) -> np.ndarray:
    return -inputs.distance  # type: ignore[attr-defined, no-any-return]


@pytest.mark.parametrize("batched", [False, True])
def test_wrench_actions_stay_within_limits(batched: bool) -> None:
    scenario = {**NAVIGATION, "defaults": {"radius": 0.15, "max_force": 2.0, "max_torque": 0.5}}
    env = envs.ArenaEnv(scenario, randomize=True, action="wrench", batched=batched)
    assert np.allclose(env.action_space.high, [2.0, 0.5])
    env.reset(seed=0)
    env.step(np.array([2.0, 0.5]))
    source = env.world.batch if batched else env.world.sim  # type: ignore[union-attr]
    assert source is not None and source.force[0] == 2.0 and source.torque[0] == 0.5


def test_bad_arguments_are_named() -> None:
    with pytest.raises(ValueError, match="unknown agent 'nobody'.*'west'"):
        envs.ArenaEnv("crossing", agent="nobody")
    with pytest.raises(ValueError, match="num_envs must be an integer from 1"):
        envs.ArenaVectorEnv("crossing", 0)
    with pytest.raises(ValueError, match="action_dt"):
        envs.ArenaEnv("crossing", action_dt=0.0105, overrides={"dt": 0.01})
    with pytest.raises(ValueError, match="action 'torque' is not one of speed, wrench"):
        envs.ArenaEnv("crossing", action="torque")
    env = envs.ArenaEnv("crossing", overrides=FAST)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="NaN or inf"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match=r"outside the action space: entry \(0,\) = 5.0"):
        env.step(np.array([5.0, 0.0]))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))


def test_an_agent_that_left_cannot_act() -> None:
    env = envs.ArenaParallelEnv(NAVIGATION, randomize=True)
    obs, _ = env.reset(seed=1)
    while env.agents:
        obs, *_ = env.step({"robot": steer(obs["robot"])})
    with pytest.raises(RuntimeError, match="every agent left"):
        env.step({"robot": np.zeros(2)})
    crossing = envs.ArenaParallelEnv("crossing", overrides=FAST)
    crossing.reset(seed=0)
    with pytest.raises(KeyError, match="unknown agent 'x'"):
        crossing.step({"x": np.zeros(2)})
    with pytest.raises(ValueError, match="no action for agent"):
        crossing.step({"west": np.zeros(2)})
    crossing.agents.remove("north")  # as if it had left
    with pytest.raises(ValueError, match="agent 'north' has left"):
        crossing.step({a: np.zeros(2) for a in crossing.possible_agents})


def test_missing_extra_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "gymnasium", None)
    monkeypatch.delitem(sys.modules, "robotarena.scenarios.envs.single", raising=False)
    monkeypatch.delattr(envs, "ArenaEnv", raising=False)
    with pytest.raises(ImportError, match=r"pip install 'robotarena\[rl\]'"):
        _ = envs.ArenaEnv


def test_a_goal_task_gives_the_goal_and_its_tolerance() -> None:
    scenario = {**NAVIGATION, "robots": [{"name": "robot", "start": [1.0, 1.0, 0.0],
                                          "task": {"kind": "goal", "goal": [3.0, 1.5],
                                                   "tolerance": 0.3}}]}
    env = envs.ArenaEnv(scenario, batched=False)
    assert env.prepared.tolerances.tolist() == [0.3]
    obs, info = env.reset(seed=0)
    assert info["goal"].tolist() == [3.0, 1.5]
    term = False
    while not term:
        obs, _, term, trunc, info = env.step(steer(obs))
        assert not trunc
    sim = env.world.sim
    assert sim is not None and info["is_success"]
    assert 0.05 < sim.metrics.completion_time[0] < 10.0
    assert envs.ArenaEnv(scenario, tolerance=0.1).prepared.tolerances.tolist() == [0.1]
    maze = envs.ArenaEnv("maze", overrides={"dt": 0.01})
    task = maze.prepared.base.robots_resolved()[0].task
    assert maze.prepared.goals[0].tolist() == list(task.goal)
    free = {**scenario, "robots": [{"name": "robot", "start": [1.0, 1.0, 0.0],
                                    "task": {"kind": "free"}}]}
    with pytest.raises(ValueError, match="agent 'robot' has no goal"):
        envs.ArenaEnv(free)
    assert envs.ArenaEnv(free, randomize=True).reset(seed=0)[0].shape == (4,)


def diverging(force: float) -> dict[str, object]:
    """NAVIGATION with a robot that a wrench of ``force`` N throws through a wall."""
    return {**NAVIGATION, "defaults": {**NAVIGATION["defaults"], "max_force": force},  # type: ignore[dict-item]
            "robots": [{"name": "robot", "start": [3.0, 2.0, 0.0], "path": [[1.0, 1.0]]}]}


def test_a_diverging_world_reports_as_a_simulation_does() -> None:
    """Thrown out of the arena: the batch kernel stops the world's clock and state where
    it diverged, as a Simulation stops stepping, with the same message."""
    outcomes = []
    for batched in (True, False):
        env = envs.ArenaEnv(diverging(2e4), action="wrench", batched=batched)
        env.reset(seed=0)
        outcomes.append(env.step(np.array([2e4, 0.0])))
    (a, ra, ta, ua, ia), (b, rb, tb, ub, ib) = outcomes
    assert np.array_equal(a, b) and (ra, ta, ua) == (rb, tb, ub) and ta and not ua
    assert ia["t"] == ib["t"] == pytest.approx(0.02)  # stopped at its second step
    assert np.array_equal(ia["pose"], ib["pose"])
    assert ia["diverged"] == ib["diverged"] and "left the arena" in ia["diverged"]


@pytest.mark.parametrize("batched", [True, False])
def test_a_diverging_world_leaves_the_others_alone(batched: bool) -> None:
    """World 0's robot thrown through its walls at 5e4 N, again and again: world 1 (idle)
    steps exactly as its own single env, untouched; infos say which world diverged."""
    scenario = diverging(1e5)
    vec = envs.ArenaVectorEnv(scenario, 2, action="wrench", batched=batched)
    vec.reset(seed=0)
    single = envs.ArenaEnv(scenario, action="wrench", batched=False)
    single.reset(seed=1)
    seen = 0
    for _ in range(6):
        obs, _, term, _, info = vec.step(np.array([[5.2e4, 0.0], [0.0, 0.0]]))
        alone, *_ = single.step(np.zeros(2))
        assert np.array_equal(obs[1], alone) and info["collisions"][1] == 0 and not term[1]
        if "diverged" in info:
            seen += 1
            assert info["_diverged"].tolist() == [True, False]
            assert "robot 'robot'" in info["diverged"][0] and info["diverged"][1] == ""
    assert seen == 3  # every other step: the next one resets world 0


def action_cost(inputs: object) -> np.ndarray:
    """A team reward from the actions the caller gave: minus their total magnitude."""
    action = inputs.action  # type: ignore[attr-defined]
    return np.full(action.shape[0], -float(np.abs(action).sum()))


def test_a_custom_reward_sees_the_actions_as_given() -> None:
    """The agents done (one agent's goal is 0.1 m away) still send actions: the reward
    function sees them on either kernel."""
    scenario = {**NAVIGATION, "robots": [
        {"name": "near", "start": [1.0, 1.0, 0.0], "path": [[1.1, 1.0]]},
        {"name": "far", "start": [3.0, 3.0, 0.0], "path": [[1.0, 3.0]]}]}
    runs = []
    for batched in (True, False):
        vec = envs.ArenaVectorEnv(scenario, 2, batched=batched, tolerance=0.2,
                                  reward=f"{__name__}:action_cost")
        vec.reset(seed=0)
        runs.append([vec.step(np.full((2, 2, 2), 0.3))[1] for _ in range(3)])
    assert np.array_equal(np.array(runs[0]), np.array(runs[1]))
    # 'near' done, its reward 0; 'far' pays for the world's four actions of 0.3, near's too
    assert runs[0][2][0].tolist() == [0.0, pytest.approx(-1.2)]


def test_too_many_robots_in_all_worlds_are_refused() -> None:
    with pytest.raises(ValueError, match=r"num_envs 12501 worlds of 4 robots are 50,004 robots"):
        envs.ArenaVectorEnv("crossing", 12_501, overrides=FAST)
    vec = envs.ArenaVectorEnv(NAVIGATION, 2, randomize=True)
    a, _ = vec.reset(seed=np.int64(3))
    b, _ = vec.reset(seed=3)
    assert np.array_equal(a, b)


def test_neighbours_at_equal_distances_come_in_the_robots_order() -> None:
    """Robot 0 between robots 1 and 2 at 1 m each: robot 1 first, also when the
    distances differ in their last bits (as a batch world's offset rounds them)."""
    from robotarena.scenarios.envs.observation import layout_for, observe

    layout = layout_for(3, 2, None, None, 0, 0.0, (4.0, 4.0))
    agents = np.array([0])
    goals = np.array([[3.0, 3.0]])
    for nudge in (0.0, 3e-15, -3e-15):
        x = np.array([2.0, 1.0 + nudge, 3.0])
        state = (x, np.full(3, 2.0), np.zeros(3), np.array([0.0, 0.5, -0.5]), np.zeros(3))
        obs = observe(layout, agents, state, goals, None)[0]
        assert obs[5] == pytest.approx(-1.0) and obs[10] == pytest.approx(1.0)  # 1, then 2
