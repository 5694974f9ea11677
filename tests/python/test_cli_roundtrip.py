"""The Python API against `anv1 flappy train`: the same run, generation for generation, whichever side
starts it and whichever continues it."""
from __future__ import annotations

import pytest

import anv1
from conftest import python_generation, read_csv, run_cli

SEED = 3
GENERATIONS = 8
SPLIT = 4  # where a run is handed over between the CLI and Python
ALGOS = ["anv1", "batchu"]


@pytest.mark.parametrize("algo", ALGOS)
def test_python_loop_reproduces_cli_generations_csv(cli_runs, algo):
    expected = read_csv(cli_runs.train(algo, SEED, GENERATIONS) / "generations.csv")
    strategy = anv1.flappy.make_strategy(algo, SEED)
    got = [python_generation(strategy, SEED) for _ in range(GENERATIONS)]
    assert len(expected) == GENERATIONS
    for g in range(GENERATIONS):
        assert got[g] == expected[g], f"generation {g}"
    assert strategy.generation == GENERATIONS


@pytest.mark.parametrize("algo", ALGOS)
def test_python_save_then_cli_init_state_continues_the_run(cli, cli_runs, tmp_path, algo):
    expected = read_csv(cli_runs.train(algo, SEED, GENERATIONS) / "generations.csv")
    strategy = anv1.flappy.make_strategy(algo, SEED)
    for _ in range(SPLIT):
        python_generation(strategy, SEED)
    state = tmp_path / "python.state"
    strategy.save(state)
    out = tmp_path / "continued"
    run_cli(cli, "flappy", "train", "--algo", algo, "--seed", str(SEED), "--generations", str(GENERATIONS),
            "--init-state", str(state), "--out", str(out))
    continued = read_csv(out / "generations.csv")
    assert [r["generation"] for r in continued] == [str(g) for g in range(SPLIT, GENERATIONS)]
    assert continued == expected[SPLIT:]


@pytest.mark.parametrize("algo", ALGOS)
def test_python_loads_cli_checkpoint_and_continues_the_run(cli, cli_runs, tmp_path, algo):
    expected = read_csv(cli_runs.train(algo, SEED, GENERATIONS) / "generations.csv")
    out = tmp_path / "first_part"
    run_cli(cli, "flappy", "train", "--algo", algo, "--seed", str(SEED), "--generations", str(SPLIT),
            "--out", str(out))
    strategy = anv1.flappy.make_strategy(algo, SEED)
    strategy.load(out / "checkpoint.bin")
    assert strategy.generation == SPLIT
    assert strategy.best is None  # a strategy state holds no fitness
    got = [python_generation(strategy, SEED) for _ in range(SPLIT, GENERATIONS)]
    assert got == expected[SPLIT:]


def test_cli_refuses_a_python_state_of_another_network(cli, tmp_path):
    strategy = anv1.Anv1Strategy(anv1.flappy.policy_shape(12), SEED)  # the CLI's run uses 3-50-1
    strategy.save(tmp_path / "other.state")
    import subprocess
    done = subprocess.run([cli, "flappy", "train", "--algo", "anv1", "--seed", str(SEED), "--generations", "2",
                           "--init-state", str(tmp_path / "other.state"), "--out", str(tmp_path / "run"),
                           "--threads", "1", "--quiet"], capture_output=True, text=True)
    assert done.returncode != 0
    assert "3-12-1" in done.stderr and "3-50-1" in done.stderr
