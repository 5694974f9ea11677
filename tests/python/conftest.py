"""Shared pieces of the Python tests: the CLI binary, CLI runs, and generations.csv in the CLI's format."""
from __future__ import annotations

import csv
import os
import shutil
import subprocess
from pathlib import Path

import pytest


def _find_cli() -> str | None:
    path = os.environ.get("ANV1_CLI") or shutil.which("anv1")
    return path if path and Path(path).is_file() else None


@pytest.fixture(scope="session")
def cli() -> str:
    """The `anv1` binary: $ANV1_CLI, else `anv1` on PATH. Missing: a failure under ANV1_REQUIRE_CLI=1
    (tools/test.sh, where it must have been built), else a skip."""
    path = _find_cli()
    if path is None:
        why = ("no anv1 CLI: set ANV1_CLI to the binary (e.g. build/apps/anv1/anv1) or put anv1 on PATH"
               + (f" (ANV1_CLI={os.environ['ANV1_CLI']!r} is not a file)" if os.environ.get("ANV1_CLI") else ""))
        if os.environ.get("ANV1_REQUIRE_CLI") == "1":
            pytest.fail(why + "; ANV1_REQUIRE_CLI=1 requires it")
        pytest.skip(why)
    return path


def run_cli(cli: str, *args: str) -> None:
    """Runs the CLI (one thread: the numbers do not depend on it, the shared cores do)."""
    done = subprocess.run([cli, *args, "--threads", "1", "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, f"{cli} {' '.join(args)} exited {done.returncode}:\n{done.stderr}"


def read_csv(path: Path) -> list[dict[str, str]]:
    """generations.csv rows, every column but the wall-clock seconds."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        del r["seconds"]
    return rows


def g10(x: float) -> str:
    """A number as generations.csv prints it (an ostream at precision 10, i.e. %.10g)."""
    return "%.10g" % x


def csv_row(generation: int, fitness, result, resistance: float) -> dict[str, str]:
    """The row generations.csv would hold for a generation: mean as the C++ computes it, a left-to-right
    double sum over N (Python's sum() rounds differently from 3.12 on)."""
    total = 0.0
    for f in fitness:
        total += float(f)
    best = max(float(f) for f in fitness)
    row = {"generation": str(generation), "best": g10(best), "normalized_score": g10(total / len(fitness)),
           "min": g10(min(float(f) for f in fitness))}
    for name, value in result.metrics.items():
        row[name] = g10(value)
    row["mutation_resistance"] = g10(resistance)
    return row


def python_generation(strategy, seed: int) -> dict[str, str]:
    """One generation of the Python loop: ask, anv1.flappy.evaluate, tell; returns its CSV row."""
    import anv1

    generation, resistance = strategy.generation, strategy.resistance
    result = anv1.flappy.evaluate(strategy.ask(), strategy.shape, seed, generation, details=True)
    strategy.tell(result.fitness)
    return csv_row(generation, result.fitness, result, resistance)


class CliRuns:
    """Uninterrupted CLI runs, made once per session and shared by the tests that compare with them."""

    def __init__(self, cli: str, root: Path):
        self.cli, self.root, self.runs = cli, root, {}

    def train(self, algo: str, seed: int, generations: int) -> Path:
        key = (algo, seed, generations)
        if key not in self.runs:
            out = self.root / f"{algo}_seed{seed}_g{generations}"
            run_cli(self.cli, "flappy", "train", "--algo", algo, "--seed", str(seed), "--generations",
                    str(generations), "--out", str(out))
            self.runs[key] = out
        return self.runs[key]


@pytest.fixture(scope="session")
def cli_runs(cli, tmp_path_factory) -> CliRuns:
    return CliRuns(cli, tmp_path_factory.mktemp("cli_runs"))
