#!/usr/bin/env python3
"""Flappy throughput against a peer: anv1's policy run (flappy_throughput's `policy_1_thread`, a 3-50-1
policy per bird in Box2D worlds of 50) and flappy-bird-gymnasium 0.4.0 stepped by a 12-50-1 numpy MLP
(one bird per step, its own observation vector; reset when the bird dies), alternating round by round
(the order flipping each round) so that load from other processes hits both alike. Prints JSON: each
side's rate per round, the medians and the ratio of the medians.

Usage: flappy_peer.py --throughput PATH [--rounds N] [--seconds S]
(run.sh installs the peer into a virtual environment of its own and runs this with it)
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # pygame greets on stdout otherwise

import gymnasium  # noqa: E402
import numpy as np  # noqa: E402


def anv1_rate(throughput, seconds):
    out = subprocess.run([throughput, str(seconds)], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["policy_1_thread"]["bird_frames_per_s"]


def peer_rate(seconds, rng):
    import flappy_bird_gymnasium  # noqa: F401  (registers FlappyBird-v0)
    env = gymnasium.make("FlappyBird-v0", use_lidar=False)
    obs, _ = env.reset(seed=int(rng.integers(1 << 31)))
    n_in = obs.shape[0]
    w1 = rng.normal(0, 1, (50, n_in)).astype(np.float32)
    b1 = np.zeros(50, np.float32)
    w2 = rng.normal(0, 1, (1, 50)).astype(np.float32)
    steps, t0 = 0, time.perf_counter()
    while True:
        h = 1.0 / (1.0 + np.exp(-(w1 @ obs.astype(np.float32) + b1)))
        flap = int((1.0 / (1.0 + np.exp(-(w2 @ h))))[0] > 0.5)
        obs, _, terminated, truncated, _ = env.step(flap)
        steps += 1
        if terminated or truncated:
            obs, _ = env.reset()
        if steps % 1000 == 0 and time.perf_counter() - t0 >= seconds:
            break
    rate = steps / (time.perf_counter() - t0)
    env.close()
    return rate


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--throughput", required=True, help="the build's bench/flappy_throughput/flappy_throughput")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--seconds", type=float, default=1.0, help="per side per round")
    a = p.parse_args()
    if a.rounds < 1 or a.seconds <= 0:
        p.error("--rounds must be >= 1 and --seconds > 0")
    rng = np.random.default_rng(1)
    anv1, peer = [], []
    for r in range(a.rounds):
        for side in (("anv1", "peer") if r % 2 == 0 else ("peer", "anv1")):
            if side == "anv1":
                anv1.append(anv1_rate(a.throughput, a.seconds))
            else:
                peer.append(peer_rate(a.seconds, rng))
        print(json.dumps({"round": r + 1, "anv1_bird_frames_per_s": round(anv1[-1]),
                          "peer_steps_per_s": round(peer[-1])}), file=sys.stderr)
    import flappy_bird_gymnasium
    result = {
        "benchmark": "flappy_peer",
        "anv1": "flappy_throughput policy_1_thread: 3-50-1 sigmoid policies, 50 birds per Box2D world, 1 thread",
        "peer": f"flappy-bird-gymnasium {getattr(flappy_bird_gymnasium, '__version__', '0.4.0')}, FlappyBird-v0 "
                "(use_lidar=False), a 12-50-1 numpy sigmoid MLP, 1 thread",
        "rounds": a.rounds,
        "anv1_bird_frames_per_s_rounds": [round(x) for x in anv1],
        "peer_steps_per_s_rounds": [round(x) for x in peer],
        "anv1_bird_frames_per_s_median": round(statistics.median(anv1)),
        "peer_steps_per_s_median": round(statistics.median(peer)),
        "ratio_of_medians": round(statistics.median(anv1) / statistics.median(peer), 2),
    }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
