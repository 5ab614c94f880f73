#!/usr/bin/env python3
# sac_reference.py: the same SAC update as lnt's (two 256-256 critics, a
# tanh-Gaussian actor, automatic entropy tuning, Polyak targets), written the
# usual PyTorch way, for `lnt bench --python` to compare against.
#
# Usage: python3 sac_reference.py [--obs 17] [--act 6] [--batch 256] [--seconds 3]
# Prints one JSON object: {"batch": B, "sac_updates_per_second": U,
# "torch_threads": T, "openblas_threads": O}. It runs on one thread, as lnt's
# update does: OpenBLAS keeps a thread pool of its own besides libtorch's, so
# both are pinned before torch is imported.
# Needs Debian's python3-torch (the same libtorch as lnt).

import argparse
import ctypes
import json
import math
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
import time

import torch
from torch import nn


def mlp(inputs, outputs, hidden):
    """A ReLU MLP."""
    layers, width = [], inputs
    for h in hidden:
        layers += [nn.Linear(width, h), nn.ReLU()]
        width = h
    layers.append(nn.Linear(width, outputs))
    return nn.Sequential(*layers)


class Sac:
    """SAC with two critics, as in CleanRL's sac_continuous_action.py."""

    def __init__(self, obs, act, hidden, lr=3e-4, gamma=0.99, tau=0.005):
        self.act, self.gamma, self.tau = act, gamma, tau
        self.actor = mlp(obs, 2 * act, hidden)
        self.q1, self.q2 = mlp(obs + act, 1, hidden), mlp(obs + act, 1, hidden)
        self.q1_target, self.q2_target = mlp(obs + act, 1, hidden), mlp(obs + act, 1, hidden)
        self.q1_target.load_state_dict(self.q1.state_dict())
        self.q2_target.load_state_dict(self.q2.state_dict())
        self.q_optimizer = torch.optim.Adam(list(self.q1.parameters()) + list(self.q2.parameters()), lr=lr)
        self.actor_optimizer = torch.optim.Adam(self.actor.parameters(), lr=lr)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.alpha_optimizer = torch.optim.Adam([self.log_alpha], lr=lr)
        self.target_entropy = -act

    def sample(self, obs):
        """Reparameterised tanh-Gaussian action and its log-probability."""
        mean, log_std = self.actor(obs).chunk(2, dim=-1)
        log_std = -5 + 0.5 * 7 * (torch.tanh(log_std) + 1)
        std = log_std.exp()
        u = mean + std * torch.randn_like(mean)
        a = torch.tanh(u)
        log_prob = (-0.5 * ((u - mean) / std) ** 2 - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
        log_prob -= (2 * (math.log(2) - u - nn.functional.softplus(-2 * u))).sum(-1)
        return a, log_prob

    def update(self, obs, action, reward, next_obs, done):
        """One SAC update: critics, actor, temperature, targets."""
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            next_a, next_logp = self.sample(next_obs)
            x = torch.cat([next_obs, next_a], -1)
            q_next = torch.min(self.q1_target(x), self.q2_target(x)).squeeze(-1) - alpha * next_logp
            target = reward + self.gamma * (1 - done) * q_next
        x = torch.cat([obs, action], -1)
        q_loss = ((self.q1(x).squeeze(-1) - target) ** 2).mean() + ((self.q2(x).squeeze(-1) - target) ** 2).mean()
        self.q_optimizer.zero_grad()
        q_loss.backward()
        self.q_optimizer.step()

        a, logp = self.sample(obs)
        x = torch.cat([obs, a], -1)
        actor_loss = (alpha * logp - torch.min(self.q1(x), self.q2(x)).squeeze(-1)).mean()
        self.actor_optimizer.zero_grad()
        actor_loss.backward()
        self.actor_optimizer.step()

        alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.alpha_optimizer.zero_grad()
        alpha_loss.backward()
        self.alpha_optimizer.step()

        with torch.no_grad():
            for net, target_net in ((self.q1, self.q1_target), (self.q2, self.q2_target)):
                for p, tp in zip(net.parameters(), target_net.parameters()):
                    tp.mul_(1 - self.tau).add_(p, alpha=self.tau)


def openblas_threads():
    """The threads of the OpenBLAS that torch loaded, or -1 if it is another BLAS."""
    for name in (None, "libopenblas.so.0"):
        try:
            return ctypes.CDLL(name).openblas_get_num_threads()
        except (OSError, AttributeError):
            pass
    return -1


def main():
    """Time SAC updates on a preallocated random replay buffer."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--obs", type=int, default=17)
    parser.add_argument("--act", type=int, default=6)
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--seconds", type=float, default=3.0)
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)

    size = 10000
    buffer = {
        "obs": torch.randn(size, args.obs), "action": torch.rand(size, args.act) * 2 - 1,
        "reward": torch.randn(size), "next_obs": torch.randn(size, args.obs), "done": torch.zeros(size),
    }
    agent = Sac(args.obs, args.act, [256, 256])

    def one_update():
        idx = torch.randint(0, size, (args.batch,))
        agent.update(*(buffer[k][idx] for k in ("obs", "action", "reward", "next_obs", "done")))

    for _ in range(20):  # warm-up
        one_update()
    n, start = 0, time.perf_counter()
    while time.perf_counter() - start < args.seconds:
        one_update()
        n += 1
    rate = n / (time.perf_counter() - start)
    print(json.dumps({"batch": args.batch, "sac_updates_per_second": rate,
                      "torch_threads": torch.get_num_threads(), "openblas_threads": openblas_threads()}))


if __name__ == "__main__":
    main()
