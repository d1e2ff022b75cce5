"""Learn goal-reaching with the cross-entropy method on ArenaVectorEnv, numpy only.

The task is ``robotarena/Navigation-v0``'s: one robot, an empty 4 x 4 m arena, a start and
a goal drawn per episode; success is the robot's centre within 0.05 m of the goal before
10 s. The policy is linear with a tanh: ``action = high * tanh(W @ obs + b)`` (obs: the
goal in the robot's frame, m, and its v, w), 10 parameters. Each generation the
cross-entropy method draws ``population`` parameter vectors from a Gaussian, runs each on
the same ``episodes`` episodes (all candidates' episodes are worlds of one vector env,
stepped as one batch), and refits the Gaussian to the best quarter (plus a decaying
noise); the mean policy's success rate on held-out episodes is the learning curve.

    python examples/train_navigation.py --out docs/learning_curve.png
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from robotarena.scenarios.envs import ArenaVectorEnv
from robotarena.scenarios.envs.registry import NAVIGATION

OBS = 4
ACT = 2
PARAMS = ACT * OBS + ACT
EVAL_SEED = 10_000
"""Seeds of the held-out episodes (training episodes use other seeds)."""


def act(params: np.ndarray, obs: np.ndarray, high: np.ndarray) -> np.ndarray:
    """Actions (M, 2) of the policies ``params`` (M, 10) on observations (M, 4)."""
    w = params[:, :ACT * OBS].reshape(-1, ACT, OBS)
    b = params[:, ACT * OBS:]
    return high * np.tanh(np.einsum("mij,mj->mi", w, obs) + b)


def rollout(env: ArenaVectorEnv, policy: Callable[[np.ndarray], np.ndarray],
            seed: int | list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Every world's first episode from ``reset(seed=seed)``: returns and successes (M,)."""
    obs, _ = env.reset(seed=seed)
    m = env.num_envs
    returns = np.zeros(m)
    success = np.zeros(m, dtype=bool)
    running = np.ones(m, dtype=bool)
    while running.any():
        obs, reward, term, trunc, info = env.step(policy(obs))
        returns += np.where(running, reward, 0.0)
        ended = running & (term | trunc)
        success[ended] = info["is_success"][ended]
        running &= ~ended
    return returns, success


@dataclass
class History:
    """The learning curve: per generation, the mean policy's held-out success rate."""

    random_success: float = 0.0
    random_return: float = 0.0
    success: list[float] = field(default_factory=list)
    mean_return: list[float] = field(default_factory=list)
    seconds: list[float] = field(default_factory=list)
    """Processor time used so far, s (one core's work, whatever else the machine runs)."""


def train(generations: int = 10, population: int = 16, episodes: int = 6, eval_episodes: int = 32,
          seed: int = 0, log: Callable[[str], None] | None = print) -> tuple[np.ndarray, History]:
    """Cross-entropy method; returns the final mean parameters and the history."""
    rng = np.random.default_rng(seed)
    train_env = ArenaVectorEnv(NAVIGATION, population * episodes, randomize=True)
    eval_env = ArenaVectorEnv(NAVIGATION, eval_episodes, randomize=True)
    high = train_env.single_action_space.high.astype(np.float64)
    history = History()
    start = time.process_time()
    random_returns, random_success = rollout(
        eval_env, lambda o: rng.uniform(-high, high, (len(o), ACT)), EVAL_SEED)
    history.random_success = float(random_success.mean())
    history.random_return = float(random_returns.mean())
    if log is not None:
        log(f"random policy: success {history.random_success:.0%} on {eval_episodes} episodes")
    mean, std = np.zeros(PARAMS), np.ones(PARAMS)
    elites = max(2, population // 4)
    for g in range(generations):
        candidates = mean + std * rng.standard_normal((population, PARAMS))
        per_world = np.repeat(candidates, episodes, axis=0)
        # every candidate meets the same episodes (common random numbers)
        seeds = [seed + 1000 * (g + 1) + e for _ in range(population) for e in range(episodes)]
        returns, _ = rollout(train_env, lambda o, p=per_world: act(p, o, high), seeds)
        score = returns.reshape(population, episodes).mean(axis=1)
        best = candidates[np.argsort(score)[-elites:]]
        mean, std = best.mean(axis=0), best.std(axis=0) + 0.2 / (g + 1)
        tiled = np.broadcast_to(mean, (eval_episodes, PARAMS))
        eval_returns, ok = rollout(eval_env, lambda o, p=tiled: act(p, o, high), EVAL_SEED)
        history.success.append(float(ok.mean()))
        history.mean_return.append(float(eval_returns.mean()))
        history.seconds.append(time.process_time() - start)
        if log is not None:
            log(f"generation {g + 1:2d}: success {ok.mean():.0%}, return "
                f"{eval_returns.mean():+.2f}, {history.seconds[-1]:.0f} s of CPU")
    return mean, history


def plot(history: History, out: Path) -> None:
    """The learning curve as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5), dpi=100)
    gens = np.arange(1, len(history.success) + 1)
    ax.plot(gens, 100 * np.array(history.success), marker="o", label="CEM mean policy")
    ax.axhline(100 * history.random_success, color="grey", linestyle="--",
               label="random policy")
    ax.axhline(80, color="tab:red", linewidth=0.8, linestyle=":", label="80 %")
    ax.set_xlabel("generation (CPU s so far below)")
    ax.set_xticks(gens, [f"{g}\n{t:.0f}" for g, t in zip(gens, history.seconds, strict=True)])
    ax.set_ylabel("success on held-out episodes (%)")
    ax.set_ylim(-2, 102)
    ax.set_title("Navigation-v0: cross-entropy method, linear policy")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--generations", type=int, default=10)
    parser.add_argument("--population", type=int, default=16)
    parser.add_argument("--episodes", type=int, default=6, help="episodes per candidate")
    parser.add_argument("--eval-episodes", type=int, default=32)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=None, help="learning curve PNG")
    args = parser.parse_args()
    _, history = train(args.generations, args.population, args.episodes, args.eval_episodes,
                       args.seed)
    if args.out is not None:
        plot(history, args.out)
        print(f"learning curve: {args.out}")


if __name__ == "__main__":
    main()
