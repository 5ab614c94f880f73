"""A learner that is not lnt's, with and without lnt.SafetyWrapper: a small DQN in PyTorch (this file's
own) on the 4x4 gridworld, 3 seeds each, the same budget of env steps. Without the wrapper every episode's
end is a hard reset (the status quo); with it, lnt's reset agent vetoes the DQN's risky actions, brings
the system back and calls a hard reset only after a failed reset. The deployed return of the greedy DQN
stands beside the idle policy's on the same evaluation episodes.

Usage: dqn_safety_wrapper.py OUT_DIR [ENV_STEPS]
  writes OUT_DIR/runs.json (one record per run), OUT_DIR/table.txt, and the wrapped runs' folders;
dqn_safety_wrapper.py --table OUT_DIR rebuilds table.txt from runs.json."""
import copy
import json
import pathlib
import sys

import numpy as np
import torch

import lnt

HERE = pathlib.Path(__file__).resolve().parent
CONFIG = HERE.parents[1] / "configs" / "gridworld4x4-lnt.toml"
EVAL_EPISODES = 20


class DQN:
    """Double DQN with a replay buffer and a target network, on one thread."""

    def __init__(self, obs_size, actions, seed, hidden=64, lr=5e-4, batch=32, capacity=20000, gamma=0.99,
                 learning_starts=500, target_every=250, epsilon_steps=8000):
        torch.manual_seed(seed)
        self.rng = np.random.default_rng(seed)
        self.net = torch.nn.Sequential(torch.nn.Linear(obs_size, hidden), torch.nn.ReLU(),
                                       torch.nn.Linear(hidden, hidden), torch.nn.ReLU(),
                                       torch.nn.Linear(hidden, actions))
        self.target = copy.deepcopy(self.net)
        self.optimiser = torch.optim.Adam(self.net.parameters(), lr=lr)
        self.actions, self.batch, self.gamma = actions, batch, gamma
        self.learning_starts, self.target_every, self.epsilon_steps = learning_starts, target_every, epsilon_steps
        self.obs = np.zeros((capacity, obs_size), np.float32)
        self.next_obs = np.zeros((capacity, obs_size), np.float32)
        self.action = np.zeros(capacity, np.int64)
        self.reward = np.zeros(capacity, np.float32)
        self.terminal = np.zeros(capacity, np.float32)
        self.size = self.head = self.steps = 0

    def greedy(self, obs):
        with torch.no_grad():
            return int(self.net(torch.as_tensor(obs)).argmax())

    def act(self, obs):
        epsilon = max(0.01, 0.5 - 0.49 * self.steps / self.epsilon_steps)
        return int(self.rng.integers(self.actions)) if self.rng.random() < epsilon else self.greedy(obs)

    def observe(self, obs, action, reward, next_obs, terminal):
        i = self.head
        self.obs[i], self.action[i], self.reward[i], self.next_obs[i], self.terminal[i] = (
            obs, action, reward, next_obs, terminal)
        self.head = (self.head + 1) % len(self.obs)
        self.size = min(self.size + 1, len(self.obs))
        self.steps += 1

    def update(self):
        if self.size < self.learning_starts:
            return
        i = self.rng.integers(self.size, size=self.batch)
        obs, next_obs = torch.as_tensor(self.obs[i]), torch.as_tensor(self.next_obs[i])
        with torch.no_grad():
            best = self.net(next_obs).argmax(1, keepdim=True)
            value = self.target(next_obs).gather(1, best).squeeze(1)
            target = torch.as_tensor(self.reward[i]) + self.gamma * (1 - torch.as_tensor(self.terminal[i])) * value
        q = self.net(obs).gather(1, torch.as_tensor(self.action[i]).unsqueeze(1)).squeeze(1)
        loss = torch.nn.functional.smooth_l1_loss(q, target)
        self.optimiser.zero_grad()
        loss.backward()
        self.optimiser.step()
        if self.steps % self.target_every == 0:
            self.target.load_state_dict(self.net.state_dict())


def train(env, agent, env_steps_of):
    """The loop of any Gymnasium learner; a vetoed action (info["executed"] False) is not stored."""
    obs, _ = env.reset()
    episodes_ended = 0
    while not env_steps_of(episodes_ended):
        action = agent.act(obs)
        next_obs, reward, terminated, truncated, info = env.step(action)
        if info.get("executed", True):
            agent.observe(obs, action, reward, next_obs, terminated)
            agent.update()
        obs = next_obs
        if terminated or truncated:
            episodes_ended += 1
            if env_steps_of(episodes_ended):
                break
            obs, _ = env.reset()
    return episodes_ended


def deployed(policy, episodes=EVAL_EPISODES):
    """(mean return, success rate) of `policy` on the gridworld's evaluation episodes."""
    env, returns, wins = lnt.make("gridworld-4x4"), [], 0
    for e in range(episodes):
        obs, _ = env.reset(seed=10_000 + e)
        total = 0.0
        for _ in range(env.horizon):
            obs, reward, terminated, truncated, info = env.step(policy(obs))
            total += reward
            if info["success"]:
                wins += 1
            if terminated or truncated or info["success"]:
                break
        returns.append(total)
    return float(np.mean(returns)), wins / episodes


def run(out, mode, seed, env_steps):
    torch.set_num_threads(1)
    agent = DQN(16, 4, seed)
    if mode == "wrapped":
        env = lnt.SafetyWrapper(CONFIG, [f"run.total_steps={env_steps}", f"run.seed={seed}"], policy=agent.greedy,
                                run_dir=out / f"wrapped-seed{seed}", overwrite=True)
        train(env, agent, lambda _: env.ended)
        c = env.close().summary["counters"]
        hard_resets, forward_steps, total = c["hard_resets"], c["forward_steps"], c["env_steps"]
    else:
        env = lnt.make("gridworld-4x4")
        steps = [0]
        step = env.step

        def counted(action):
            steps[0] += 1
            return step(action)

        env.step = counted
        # every episode's end is a hard reset: a person puts the system back
        hard_resets = train(env, agent, lambda _: steps[0] >= env_steps)
        forward_steps = total = steps[0]
    ret, success = deployed(agent.greedy)
    idle_ret, _ = deployed(lambda obs: 0)
    return {"mode": mode, "seed": seed, "env_steps": total, "forward_steps": forward_steps,
            "hard_resets": hard_resets, "deployed_return": ret, "deployed_success": success,
            "idle_return": idle_ret}


def table(runs):
    lines = [f"{'loop':<10}{'hard resets (3 seeds)':<24}{'mean':>8}{'deployed return':>17}{'success':>9}{'idle':>8}"]
    for mode in ("plain", "wrapped"):
        rs = [r for r in runs if r["mode"] == mode]
        lines.append(f"{mode:<10}{str([r['hard_resets'] for r in rs]):<24}{np.mean([r['hard_resets'] for r in rs]):>8.1f}"
                     f"{np.mean([r['deployed_return'] for r in rs]):>17.1f}"
                     f"{np.mean([r['deployed_success'] for r in rs]):>9.2f}{rs[0]['idle_return']:>8.1f}")
    return "\n".join(lines) + "\n"


def main(argv):
    if argv[:1] == ["--table"]:
        out = pathlib.Path(argv[1])
        runs = json.loads((out / "runs.json").read_text())
    else:
        out = pathlib.Path(argv[0])
        env_steps = int(argv[1]) if len(argv) > 1 else 20000
        out.mkdir(parents=True, exist_ok=True)
        runs = [run(out, mode, seed, env_steps) for mode in ("plain", "wrapped") for seed in range(3)]
        (out / "runs.json").write_text(json.dumps(runs, indent=1) + "\n")
    text = table(runs)
    (out / "table.txt").write_text(text)
    print(text, end="")


if __name__ == "__main__":
    main(sys.argv[1:])
